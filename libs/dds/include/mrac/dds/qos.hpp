#pragma once
/// Named QoS presets. Each preset is a data_writer/data_reader profile pair in the DDS XML
/// profile (deploy/dds/loopback.xml); code adds the per-rate deadline and liveliness lease.
#include <chrono>
#include <cstdint>
#include <string>

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

namespace mrac::dds {

enum class QosPreset {
  kLoop,     ///< JointState/JointCommand/JointSetpoint: BEST_EFFORT, KEEP_LAST 1, deadline,
             ///< MANUAL_BY_TOPIC liveliness
  kState,    ///< SafetyState: RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1, deadline
  kCommand,  ///< MotionRequest/SafetyCommand: RELIABLE, VOLATILE (no replay to late joiners)
  kStatus,   ///< ControllerStatus/GatewayStatus: BEST_EFFORT monitoring
  kResult,   ///< MotionResult: RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 8 (late joiners get the
             ///< latest results)
  kRecord,   ///< recorder readers of loop/status topics: BEST_EFFORT, KEEP_LAST 64, no deadline
  kRecordState,  ///< the recorder's SafetyState reader: kState's RELIABLE, TRANSIENT_LOCAL, but
                 ///< KEEP_LAST 64, so a recorder starved for a few cycles loses no verdict
  kRequest,  ///< mrac-move's MotionRequest/SafetyCommand writer and the recorder's second
             ///< reader of them: RELIABLE, TRANSIENT_LOCAL, so a recorder that matches after the
             ///< write still gets the request; kCommand readers (VOLATILE) get no replay
};

/// The XML profile base name of a preset: "loop", "state", "command", "status",
/// "result", "record", "record_state", "request".
const char* preset_name(QosPreset preset);

struct TopicQos {
  QosPreset preset = QosPreset::kStatus;
  std::chrono::nanoseconds deadline{0};          ///< 0 = none
  std::chrono::nanoseconds liveliness_lease{0};  ///< 0 = the profile's (infinite)
  /// "" = the default partition only. Otherwise a writer publishes in the default partition
  /// *and* this one (recorder, supervisor, monitors and other DDS tools, all in the default
  /// partition, still get every sample), and a reader reads this partition only: a joint
  /// controller in "joint2" is not even sent the other joints' samples.
  std::string partition;
  /// Writers of an EXCLUSIVE-ownership topic (TopicTraits::kExclusiveOwnership): the strength
  /// that arbitrates between writers of one instance; the highest alive one wins. Ignored
  /// elsewhere.
  std::uint32_t ownership_strength = 0;
};

/// The partition of one joint's loop samples: "joint1" ... "joint4".
std::string joint_partition(int joint_id);

/// Loop-topic QoS for a control period: deadline = max(3 periods, 3 ms) (the 2.9 deadline
/// timer rounds down to whole ms) and a MANUAL_BY_TOPIC lease of max(5 periods, 20 ms).
TopicQos loop_qos(std::chrono::nanoseconds period);

/// JointCommand QoS for a control period: loop_qos() with a MANUAL_BY_TOPIC lease of
/// max(1 period, 5 ms). Every command asserts the writer's liveliness; a dead or stopped owner
/// loses its joint's instance when the lease runs out, and the standby writer's next command is
/// delivered. Fast DDS 2.9.1 notices the expiry about 10-17 ms late on this host, so at 100 Hz
/// the switch lands 27-30 ms after a SIGKILL (2-3 late cycles); a 20 ms lease took 37-38 ms
/// (3 late cycles, the limit of the late-command policy). docs/topics.md.
TopicQos joint_command_qos(std::chrono::nanoseconds period, std::uint32_t ownership_strength);

/// Loop-topic QoS without Fast DDS timers: the loop preset with no deadline and no liveliness
/// lease. For JointSetpoint (a controller holds the last setpoint per cycle, the supervisor has
/// its own silence timeout; no reader acts on a DDS deadline) and for the readers that only
/// watch JointState (supervisor, planner). A finite deadline or lease makes Fast DDS 2.9.1
/// re-arm a timer, and wake its event thread, on every write and every received sample. Such
/// a reader still matches a loop_qos() writer (offered deadline and lease <= infinite).
TopicQos watch_qos();

/// A controller's JointState reader: loop_qos()'s deadline (it counts missing states, the
/// design's deadline QoS), no lease: nobody acts on JointState's liveliness, and a finite
/// reader lease re-arms Fast DDS's liveliness timer on every sample. It matches the gateway's
/// loop_qos() writers (offered lease <= infinite).
TopicQos joint_state_reader_qos(std::chrono::nanoseconds period);

/// The supervisor's JointCommand reader: no deadline, but loop_qos()'s lease (max(5 periods,
/// 20 ms), as before), since the EXCLUSIVE-ownership hand-over to a standby happens in each
/// reader when it sees the owner's lease expire (a reader with an infinite lease would never
/// leave a dead primary). Not the writers' one-period lease: a lease that short expires on
/// ordinary jitter and wakes the liveliness timer (measured: the supervisor woke 2 more times
/// a cycle with it).
TopicQos joint_command_watch_qos(std::chrono::nanoseconds period);

/// JointCommand ownership strengths of a joint's primary and backup (standby) controller.
inline constexpr std::uint32_t kPrimaryStrength = 20;
inline constexpr std::uint32_t kBackupStrength = 10;

/// Sets EXCLUSIVE ownership (and, on a writer, the strength of `qos`).
void apply_exclusive_ownership(const TopicQos& qos, eprosima::fastdds::dds::DataWriterQos& writer);
void apply_exclusive_ownership(eprosima::fastdds::dds::DataReaderQos& reader);

/// Applies the deadline and lease of `qos` on top of a profile's QoS.
void apply(const TopicQos& qos, eprosima::fastdds::dds::DataWriterQos& writer);
void apply(const TopicQos& qos, eprosima::fastdds::dds::DataReaderQos& reader);

}  // namespace mrac::dds
