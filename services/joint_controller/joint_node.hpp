#pragma once
/// mrac-joint: one joint's controller. Answers JointState k with exactly one JointCommand
/// seq k, computed with the setpoint for cycle k (docs/topics.md, "Cycle pairing").
/// The sample path runs on the DDS listener threads: no locks, no allocation.
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "input_checks.hpp"
#include "mrac/control/joint_law.hpp"
#include "mrac/dds/publisher.hpp"
#include "mrac/dds/subscriber.hpp"
#include "mrac/msg/wire.hpp"
#include "mrac/rt/seqlock.hpp"

namespace mrac::joint {

struct JointNodeConfig {
  int joint_id = 1;  ///< 1-4
  double rate_hz = 100.0;
  bool lockstep = false;  ///< wait for the exact setpoint of each cycle instead of holding
  /// Lock-step: the first JointCommand waits until this participant's JointCommand reader
  /// matched (mrac-record: a run's recording then holds every command; under DDS Security each
  /// pair of participants matches on its own, seconds apart). Empty: no wait.
  std::string lockstep_observer;
  double observer_timeout_s = 30.0;  ///< ... or this long after the first JointState (a warning)
  double min_position_rad = -3.2;    ///< setpoints outside the joint limits are rejected
  double max_position_rad = 3.2;
  double max_setpoint_velocity_rad_s = 10.0;
  double max_sample_age_s = 0.5;  ///< stale/future stamps are rejected
  double status_rate_hz = 20.0;
  /// JointCommand ownership strength: dds::kPrimaryStrength, or dds::kBackupStrength for the
  /// standby controller, which shadows the primary and is applied only when the primary is not
  /// alive (docs/topics.md).
  std::uint32_t ownership_strength = dds::kPrimaryStrength;
  /// Restored after the reset at every activation instead of the configured initial gains
  /// (--warm-start, docs/operations.md).
  std::optional<control::AdaptedState> warm_start;
  /// Cycles to run the law after activation before the first JointCommand write (after a
  /// JointState gap of more than 10 periods: at least 1 s): a restarted or reconnected primary
  /// shadows its backup until its fast state has converged, then takes over (--sync-s).
  std::uint64_t sync_cycles = 0;
  /// Where run() saves the adapted state (atomic replace); empty = never (--state-dir).
  std::string state_file;
  double save_every_s = 1.0;  ///< 0 = only at a clean shutdown
};

struct JointNodeCounters {
  std::uint64_t commands_sent = 0;
  std::uint64_t rejected_states = 0;
  std::uint64_t rejected_setpoints = 0;
  std::uint64_t missing_setpoints = 0;
  std::int64_t step_time_max_ns = 0;
  std::int64_t sample_path_max_ns = 0;
  std::uint64_t state_saves = 0;
  std::int64_t state_save_max_ns = 0;  ///< the longest save (format + write + fsync + rename)
  std::uint64_t resent_setpoints = 0;  ///< the same setpoint again (the planner's re-send): ignored
  std::uint64_t resent_states = 0;     ///< lock-step: the same JointState again (the gateway's)
  std::uint64_t resent_commands = 0;   ///< ... answered with the same JointCommand again
};

class JointNode {
 public:
  JointNode(dds::Participant& participant, const JointNodeConfig& config, control::JointLaw law);
  Result<void> configure();
  /// Blocks until a stop signal; returns the exit code.
  int run();
  JointNodeCounters counters() const noexcept;

  /// Real-time: no allocation, locks or I/O.
  void on_state(const msg::JointState& state, const dds::SampleMeta& meta) noexcept;
  /// Real-time: no allocation, locks or I/O.
  void on_setpoint(const msg::JointSetpoint& setpoint, const dds::SampleMeta& meta) noexcept;

 private:
  struct ParkedState {
    std::uint64_t seq = 0;
    std::int64_t received_ns = 0;
    double position_rad = 0.0, velocity_rad_s = 0.0;
    double applied_voltage_v = 0.0;  ///< the command applied over the period before this sample
    std::uint8_t drive_state = static_cast<std::uint8_t>(wire::DriveStateId::kUnknown), flags = 0;
    bool valid = false;
  };
  struct SetpointSlot {
    std::uint64_t seq = 0;
    double position_rad = 0.0, velocity_rad_s = 0.0, acceleration_rad_s2 = 0.0;
    bool valid = false;
  };
  static constexpr std::size_t kRing = 32;
  // An older setpoint accepted late must not land on a newer one's slot.
  static_assert(kRing >= SequenceWindow::kMaxWindow);

  void try_answer() noexcept;
  void answer_parked() noexcept;
  bool find_setpoint(std::uint64_t seq, SetpointSlot& out) const noexcept;
  /// Lock-step: whether config_.lockstep_observer's reader matched (latched once true), or the
  /// wait for it timed out. The claim only.
  bool observer_ready(std::int64_t now_ns) noexcept;
  void publish_status(const ParkedState& state, const SetpointSlot& setpoint) noexcept;
  void reject_state(Verdict verdict) noexcept;
  void reject_setpoint(Verdict verdict) noexcept;
  /// Writes the latest adapted state to config_.state_file; off the sample path.
  void save_state();

  dds::Participant& participant_;
  JointNodeConfig config_;
  control::JointLaw law_;
  double period_s_;
  std::int64_t period_ns_;
  std::uint64_t status_every_;

  rt::Seqlock<ParkedState> parked_;
  struct AdaptedSnapshot {
    control::AdaptedState state;
    bool valid = false;
  };
  rt::Seqlock<AdaptedSnapshot> adapted_;  // written by the claim each active cycle, read by run()
  std::array<rt::Seqlock<SetpointSlot>, kRing> ring_{};
  std::atomic<std::uint64_t> latest_setpoint_seq_{0};
  std::atomic<bool> busy_{false};
  std::atomic<bool> pending_{false};

  // Touched only by the thread that holds `busy_` (the claim).
  std::uint64_t answered_seq_ = 0;
  bool active_ = false;
  std::uint64_t writer_seq_ = 0;
  std::uint64_t status_writer_seq_ = 0;
  SetpointSlot last_setpoint_{};
  std::uint64_t active_cycles_ = 0;
  std::int64_t last_received_ns_ = 0;
  /// A JointState gap longer than this many periods while active restarts the fast state.
  static constexpr std::int64_t kResyncGapPeriods = 10;
  /// After such a gap the node shadows at least this long before writing again.
  static constexpr double kResyncShadow_s = 1.0;
  std::uint64_t shadow_cycles_ = 0;  // cycles to run silently since activation or a gap
  bool observer_matched_ = false;    // lock-step: config_.lockstep_observer's reader seen
  std::int64_t observer_wait_from_ns_ = 0;
  msg::JointCommand command_;
  msg::ControllerStatus status_;

  // Touched only by the state (resp. setpoint) listener.
  InputChecks checks_;

  std::atomic<std::uint64_t> commands_sent_{0};
  std::atomic<std::uint64_t> rejected_states_{0};
  std::atomic<std::uint64_t> rejected_setpoints_{0};
  std::atomic<std::uint64_t> missing_setpoints_{0};
  std::atomic<std::uint64_t> resent_setpoints_{0};  ///< the same setpoint again: ignored
  std::atomic<std::uint64_t> resent_states_{0};     ///< lock-step: the same JointState again
  std::atomic<std::uint64_t> resent_commands_{0};   ///< ... answered with the same command
  /// Lock-step: the seq of a re-sent JointState, for the claim to send its command again.
  std::atomic<std::uint64_t> resend_seq_{0};
  std::atomic<bool> observer_timed_out_{false};  ///< for run() to log once
  std::atomic<std::uint16_t> input_flags_{0};
  std::atomic<std::int64_t> step_time_ns_{0};
  std::atomic<std::int64_t> step_time_max_ns_{0};
  std::atomic<std::int64_t> path_time_max_ns_{0};
  std::atomic<std::uint64_t> resyncs_{0};
  std::uint64_t state_saves_ = 0;       // run()'s thread only
  std::int64_t state_save_max_ns_ = 0;  // run()'s thread only
  std::atomic<std::uint8_t> last_state_verdict_{0};
  std::atomic<std::uint8_t> last_setpoint_verdict_{0};

  std::unique_ptr<dds::Publisher<msg::JointCommand>> command_pub_;
  std::unique_ptr<dds::Publisher<msg::ControllerStatus>> status_pub_;
  std::unique_ptr<dds::Subscriber<msg::JointState>> state_sub_;
  std::unique_ptr<dds::Subscriber<msg::JointSetpoint>> setpoint_sub_;
};

}  // namespace mrac::joint
