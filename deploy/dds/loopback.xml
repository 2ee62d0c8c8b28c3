<?xml version="1.0" encoding="UTF-8" ?>
<!--
  mrac-arm loopback-only DDS profile (Fast DDS 2.9). Every process loads it by default.
  - Transports: shared memory, plus UDPv4 whitelisted to 127.0.0.1. No builtin transports.
  - Discovery: unicast only. Metatraffic unicast locator and initial peers on 127.0.0.1;
    no multicast locator anywhere.
  - User data (samples): shared memory only (property mrac.user_data_transport, read by
    libs/dds), so that a same-host reader gets each sample once, not once per transport.
  - QoS presets used by libs/dds (deadline and liveliness lease are set per rate in code):
    loop_writer/loop_reader, state_writer/state_reader, command_writer/command_reader,
    status_writer/status_reader, record_reader, request_writer/request_reader.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>mrac_shm</transport_id>
        <type>SHM</type>
        <segment_size>2097152</segment_size>
        <!-- Messages a reader's port holds before the writer drops (default 512): at 1 kHz
             the recorder gets about 15 per millisecond, so 512 is a 35 ms stall. -->
        <port_queue_capacity>4096</port_queue_capacity>
        <maxInitialPeersRange>64</maxInitialPeersRange>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>mrac_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <maxInitialPeersRange>64</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="mrac_participant" is_default_profile="true">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>mrac_shm</transport_id>
          <transport_id>mrac_udp_loopback</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>5</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
            <initialAnnouncements>
              <count>5</count>
              <period><nanosec>100000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
          <avoid_builtin_multicast>true</avoid_builtin_multicast>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4><address>127.0.0.1</address></udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator>
              <udpv4><address>127.0.0.1</address></udpv4>
            </locator>
          </initialPeersList>
        </builtin>
        <!-- Samples between participants on this host go over shared memory only: without this,
             Fast DDS 2.9.1 sends every sample over both transports (libs/dds/src/
             user_data_locator.hpp). Discovery stays on UDPv4 127.0.0.1. Measured against
             samples over UDP only (docs/performance.md): less CPU at every rate, a lower median,
             and at 500 and 1000 Hz the shorter tail. A multi-host profile leaves it out
             and lists the hosts' addresses. -->
        <propertiesPolicy>
          <properties>
            <property>
              <name>mrac.user_data_transport</name>
              <value>shm</value>
            </property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>

    <!-- Loop topics (JointState, JointCommand, JointSetpoint): newest sample only. -->
    <data_writer profile_name="loop_writer">
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness><kind>MANUAL_BY_TOPIC</kind></liveliness>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="loop_reader">
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness><kind>MANUAL_BY_TOPIC</kind></liveliness>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- State topics (SafetyState): the latest verdict reaches late joiners. -->
    <data_writer profile_name="state_writer">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
    </data_writer>
    <data_reader profile_name="state_reader">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
    </data_reader>

    <!-- Result topics (MotionResult): the last few results reach late joiners (a recorder or
         an mrac-move that started after the planner answered). -->
    <data_writer profile_name="result_writer">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos>
      </topic>
    </data_writer>
    <data_reader profile_name="result_reader">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos>
      </topic>
    </data_reader>

    <!-- Command topics (MotionRequest, SafetyCommand): never replayed to late joiners. -->
    <data_writer profile_name="command_writer">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos>
      </topic>
    </data_writer>
    <data_reader profile_name="command_reader">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos>
      </topic>
    </data_reader>

    <!-- Requests of short-lived writers (mrac-move): kept for late joiners, so that a recorder
         whose reader matches only after the write still records the request. Only the
         recorder reads with request_reader; the services read with command_reader (VOLATILE),
         which a TRANSIENT_LOCAL writer never replays to. -->
    <data_writer profile_name="request_writer">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos>
      </topic>
      <!-- A short-lived writer must repair a late joiner's missed first exchange before it
           leaves: with the default 3 s heartbeat a recorder that matched after the write got
           the request only at a later periodic exchange, or never (MoveResult.*). -->
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
    </data_writer>
    <data_reader profile_name="request_reader">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
      </topic>
    </data_reader>

    <!-- Status topics (ControllerStatus, GatewayStatus): monitoring, best effort. -->
    <data_writer profile_name="status_writer">
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
    </data_writer>
    <data_reader profile_name="status_reader">
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos>
      </topic>
    </data_reader>

    <!-- Recorder readers of loop and status topics: keep a burst, never drop on a slow flush. -->
    <data_reader profile_name="record_reader">
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
      </topic>
    </data_reader>
    <!-- The recorder's SafetyState reader: like state_reader (the latched verdict on joining),
         but a burst deep, so a recorder starved for a few 50 Hz periods loses no sample (with
         depth 1 a counter gap appeared under load 20). -->
    <data_reader profile_name="record_state_reader">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
      </topic>
    </data_reader>
  </profiles>
</dds>
