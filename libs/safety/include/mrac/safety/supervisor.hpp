#pragma once
/// The safety state machine: INIT -> READY -> RUNNING -> STOPPING -> STOPPED | FAULT (latched
/// until a reset). Pure: inputs are plain values with monotonic time in ns, no I/O.
#include <array>
#include <cstdint>
#include <string>

#include "mrac/safety/safety_types.hpp"

namespace mrac::safety {

inline constexpr int kJointCount = wire::kJointCount;

struct JointLimits {
  double min_position_rad = 0.0;
  double max_position_rad = 0.0;
  double max_velocity_rad_s = 0.0;
};

struct SupervisorConfig {
  std::array<JointLimits, kJointCount> limits{};
  double max_following_error_rad = 0.0873;       ///< 5 deg
  std::int64_t silence_timeout_ns = 50'000'000;  ///< a loop writer silent this long is dead
  std::int64_t saturation_timeout_ns = 2'000'000'000;
  std::int64_t stop_timeout_ns = 3'000'000'000;  ///< STOPPING -> STOPPED at the latest
  bool auto_run = true;  ///< READY -> RUNNING without a command (after INIT or a reset)
  StopCategory fault_category = StopCategory::kCat1;
  /// RUNNING while the gateway still holds its stop this long is a fault (kGatewayStopped):
  /// the gateway did not see the reset.
  std::int64_t gateway_latch_grace_ns = 500'000'000;
  /// Lock-step (docs/safety.md, "Silence in lock-step"): silence counts the gateway's cycles
  /// (the highest JointState seq), not wall-clock time. A loop writer is silent when it is more
  /// than `silence_cycles` cycles behind the gateway, or when it is behind (nothing yet for the
  /// current cycle) and has been quiet for `lockstep_backstop_ns`; the gateway is silent when
  /// none of its JointStates came for `lockstep_backstop_ns`. The real-time bound
  /// `silence_timeout_ns` is then unused.
  bool lockstep = false;
  std::uint64_t silence_cycles = 10;
  std::int64_t lockstep_backstop_ns = 2'000'000'000;  ///< wall-clock, for a truly dead peer
};

/// What the gateway reports of its own stop latch (GatewayStatus).
struct GatewayLatch {
  bool latched = false;
  Reason fault = Reason::kNone;  ///< the gateway's own fault, if any
  int joint = 0;
};

struct JointStateInput {
  int joint_id = 0;  ///< 1-4
  std::uint64_t seq = 0;
  double position_rad = 0, velocity_rad_s = 0, voltage_v = 0;
  /// JointState.drive_state (wire::DriveStateId).
  std::uint8_t drive_state = static_cast<std::uint8_t>(wire::DriveStateId::kUnknown);
  bool all_enabled = false;
  /// The gateway stopped this drive itself: its controller missed more commands than allowed
  /// (JointState flags bit 2).
  bool controller_lost = false;
};

struct Verdict {
  SafetyStateId state = SafetyStateId::kInit;
  StopCategory category = StopCategory::kNone;
  Reason reason = Reason::kNone;
  int offending_joint = 0;
  std::string text;
};

class Supervisor {
 public:
  explicit Supervisor(const SupervisorConfig& config);

  void on_joint_state(const JointStateInput& input, std::int64_t now_ns);
  /// `seq`: the gateway cycle the setpoint is for (JointSetpoint.seq); counted in lock-step.
  void on_setpoint(int joint_id, double position_rad, double velocity_rad_s,
                   double acceleration_rad_s2, std::int64_t now_ns, std::uint64_t seq = 0);
  /// `seq`: the gateway cycle the command answers (JointCommand.seq); counted in lock-step.
  void on_command(int joint_id, double voltage_v, bool saturated, std::int64_t now_ns,
                  std::uint64_t seq = 0);
  /// A drive fault seen by the gateway (EMCY code or fault statusword) on `joint_id`.
  void on_drive_fault(int joint_id, std::uint16_t emcy_code, std::int64_t now_ns);
  /// The gateway's latch. The first report after this supervisor started tells whether it
  /// started into a running system: a latched gateway means a restart, so the supervisor
  /// holds STOPPED until a reset instead of going RUNNING by itself.
  void on_gateway_latch(const GatewayLatch& latch, std::int64_t now_ns);
  void request_stop(StopCategory category, std::int64_t now_ns);
  void request_reset(std::int64_t now_ns);
  /// Evaluates the timers (silence, saturation, stop completion). Call periodically.
  void tick(std::int64_t now_ns);

  const Verdict& verdict() const { return verdict_; }
  /// Increments on every state change (the topic counter also counts periodic publications).
  std::uint64_t changes() const { return changes_; }

 private:
  struct Watch {
    std::int64_t state_ns = -1, setpoint_ns = -1, command_ns = -1, saturated_since_ns = -1;
    std::uint64_t state_seq = 0, setpoint_seq = 0, command_seq = 0;  ///< lock-step: newest cycle
    double position_rad = 0, velocity_rad_s = 0, setpoint_rad = 0;
    bool have_setpoint = false, enabled = false, drive_fault = false, drive_known = false;
    bool enabled_in_run = false;  ///< reached Operation enabled since RUNNING was entered
  };

  void raise(Reason reason, int joint_id, const std::string& text, std::int64_t now_ns);
  void enter(SafetyStateId state, StopCategory category, Reason reason, int joint, std::string text,
             std::int64_t now_ns);
  bool all_alive(std::int64_t now_ns, Reason* why, int* joint) const;
  /// Lock-step: a writer whose newest sample is for cycle `seq`, received at `t_ns`.
  bool silent_in_lockstep(std::int64_t t_ns, std::uint64_t seq, std::int64_t now_ns) const;
  bool any_enabled() const;

  SupervisorConfig config_;
  std::array<Watch, kJointCount> watch_{};
  Verdict verdict_;
  std::uint64_t changes_ = 0;
  std::int64_t entered_ns_ = 0;
  bool fault_pending_ = false;  ///< FAULT entered while the stop executes
  bool gateway_reported_ = false;
  std::int64_t gateway_latched_since_ns_ = -1;
  std::int64_t reset_at_ns_ = -1;
  std::uint64_t cycle_ = 0;          ///< lock-step: the highest JointState seq seen
  std::int64_t last_state_ns_ = -1;  ///< lock-step: the newest JointState of any joint
};

}  // namespace mrac::safety
