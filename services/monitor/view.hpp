#pragma once
// What the monitor shows: the latest samples per joint, the safety state and the gateway
// status, and their rendering as text (one line per joint starting "joint N", one line
// "safety: <STATE>").
#include <array>
#include <cstdint>
#include <string>

#include "mrac/dds/topics.hpp"
#include "mrac/msg/wire.hpp"

namespace mrac::monitor {

inline constexpr std::size_t kJoints = wire::kJointCount;

/// Loop latency of one joint: JointCommand.stamp_ns - JointState.sync_stamp_ns of the same seq.
struct LatencyStats {
  std::int64_t last_ns = 0;
  std::int64_t max_ns = 0;
  std::uint64_t count = 0;
  std::int64_t sum_ns = 0;
};

/// Restarts of a process, seen as a new DDS participant writing its topic (a restarted
/// process is a new participant).
struct Restarts {
  std::uint64_t participant = 0;  ///< the latest writer's participant; 0 = none seen
  std::uint32_t count = 0;
  std::int64_t last_ns = 0;  ///< monotonic, when the latest new writer was seen

  void saw(std::uint64_t writer_participant, std::int64_t now_ns) {
    if (participant != 0 && writer_participant != participant) {
      ++count;
      last_ns = now_ns;
    }
    participant = writer_participant;
  }
};

struct JointView {
  std::int64_t standby_seen_ns = 0;  ///< last ControllerStatus of the joint's standby, 0 = none
  bool has_state = false;
  bool has_setpoint = false;
  bool has_command = false;
  bool has_status = false;
  msg::JointState state;
  msg::JointSetpoint setpoint;
  msg::JointCommand command;
  msg::ControllerStatus status;
  std::int64_t state_received_ns = 0;  ///< monotonic
  LatencyStats latency;
  std::uint64_t unmatched_commands = 0;  ///< commands whose JointState seq was not seen
  Restarts controller;                   ///< of ControllerStatus's writer
};

struct View {
  std::array<JointView, kJoints> joints;
  bool has_safety = false;
  msg::SafetyState safety;
  std::int64_t safety_received_ns = 0;  ///< monotonic
  bool has_gateway = false;
  msg::GatewayStatus gateway;
  std::int64_t gateway_received_ns = 0;  ///< monotonic
  std::uint32_t domain_id = 0;
  Restarts supervisor;       ///< of SafetyState's writer
  Restarts gateway_process;  ///< of GatewayStatus's writer
  Restarts planner;          ///< of JointSetpoint's writer

  /// True when every topic of every joint, the safety state and the gateway were seen.
  bool complete() const;
  /// True when nothing at all was received.
  bool empty() const;
};

/// "INIT" .. "FAULT" for SafetyState.state, "UNKNOWN(n)" otherwise.
std::string safety_state_name(std::uint8_t state);
/// What the operator can do about a stop, with its cause: " latched (joint 2: ...) ->
/// mrac-move --reset" for FAULT; "" while nothing needs doing.
std::string safety_remedy(const msg::SafetyState& state);
/// A short CiA 402 state name ("enabled", "fault", ...).
std::string drive_state_name(std::uint8_t state);
/// "mrac", "pid", ... for law_id.
std::string law_name(std::uint8_t law_id);

/// The snapshot as text; `now_ns` is monotonic (for data ages). With `columns` > 0 no line is
/// wider: the least important columns are dropped (never wrapped); 0 = no limit.
std::string render(const View& view, std::int64_t now_ns, std::size_t columns = 0);
/// The snapshot as one JSON object on one line (no newline): domain, safety, joints, gateway;
/// a topic never received is null; ages in seconds.
std::string render_json(const View& view, std::int64_t now_ns);

}  // namespace mrac::monitor
