<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Cyclone DDS (0.10, Debian's cyclonedds) settings for a peer of an mrac-arm system on this
  host: loopback only, unicast discovery, no multicast. Use it with
      CYCLONEDDS_URI=file://$PWD/deploy/dds/cyclonedds-loopback.xml <cyclone program>
  and start the system with deploy/dds/interop.xml (samples over UDP): under the default
  loopback.xml our readers take samples over shared memory only, so a Cyclone writer matches
  none of them (docs/topics.md, "Other DDS implementations").
  - Interface: 127.0.0.1 only. AllowMulticast false: SPDP goes unicast to the peer below.
  - Peer 127.0.0.1 without a port: Cyclone sends SPDP to the well-known discovery ports of
    participant indices 0..MaxAutoParticipantIndex, as Fast DDS does with initial peers and
    maxInitialPeersRange 64 (deploy/dds/*.xml). A system is about 10 participants.
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>63</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
