#pragma once
// mrac-commission's live mode (docs/commissioning.md): it stands in for the joint controllers
// of the commissioned joints. Per joint N it is a DDS participant named `mrac-joint-N` (the
// only name whose JointCommand the gateway takes for joint N) that answers each JointState
// with one JointCommand of the same seq, computed by ident::JointCommissioner. It commands 0 V
// until the supervisor says RUNNING and every drive is enabled, then excites; it aborts with
// 0 V if the supervisor leaves RUNNING or a bound would be crossed.
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mrac/dds/publisher.hpp"
#include "mrac/dds/subscriber.hpp"
#include "mrac/ident/joint_commissioner.hpp"
#include "mrac/msg/wire.hpp"
#include "mrac/rt/seqlock.hpp"
#include "mrac/rt/wake_signal.hpp"

namespace mrac::commission {

struct LiveJoint {
  int joint_id = 1;
  dds::Participant* participant = nullptr;  ///< named mrac-joint-<joint_id>
};

enum class LiveOutcome {
  kDone,               ///< every joint's excitation is over
  kBoundAbort,         ///< a bound would have been crossed
  kSupervisorStopped,  ///< the supervisor left RUNNING during the excitation
  kStartTimeout,       ///< RUNNING with every drive enabled never came
  kInterrupted,        ///< SIGINT/SIGTERM
};

struct LiveResult {
  LiveOutcome outcome = LiveOutcome::kDone;
  std::string message;
  std::uint64_t cycles = 0;
  std::uint64_t skipped_cycles = 0;  ///< seq gaps while exciting (the fit assumes none)
  /// Cycles whose applied voltage (the next JointState's) differed from the command: the
  /// gateway substituted a late command. The record holds the applied one.
  std::uint64_t substituted_commands = 0;
};

class CommissionNode {
 public:
  /// `commissioners[i]` commissions `joints[i]`.
  CommissionNode(std::vector<LiveJoint> joints, std::vector<ident::JointCommissioner> commissioners,
                 double rate_hz, double start_timeout_s);
  /// Creates the writers and readers. Errors name the DDS entity.
  Result<void> configure();
  /// Runs until done, an abort or a signal.
  LiveResult run();
  const std::vector<ident::JointCommissioner>& commissioners() const noexcept {
    return commissioners_;
  }

 private:
  struct Parked {
    std::uint64_t seq = 0;
    std::int64_t received_ns = 0;
    double position_rad = 0.0;
    double applied_voltage_v = 0.0;  ///< the command the drive applied over the period before
    std::uint8_t drive_state = static_cast<std::uint8_t>(wire::DriveStateId::kUnknown);
    std::uint8_t flags = 0;
  };
  static constexpr std::size_t kMaxJoints = wire::kJointCount;

  void on_state(std::size_t slot, const msg::JointState& state) noexcept;
  void publish(std::size_t slot, const Parked& state, double voltage_v) noexcept;
  /// Zero commands to every joint for `cycles` more cycles (so that the gateway sees the stop
  /// from us, not a lost controller).
  void hold_zero(int cycles) noexcept;

  std::vector<LiveJoint> joints_;
  std::vector<ident::JointCommissioner> commissioners_;
  double period_s_;
  double start_timeout_s_;
  std::array<rt::Seqlock<Parked>, kMaxJoints> parked_{};
  rt::WakeSignal wake_;
  std::atomic<std::uint8_t> safety_state_{wire::kNoSafetyState};
  std::atomic<std::uint32_t> safety_reason_{0};
  std::array<msg::JointCommand, kMaxJoints> command_{};
  std::array<std::uint64_t, kMaxJoints> writer_seq_{};
  std::array<std::unique_ptr<dds::Publisher<msg::JointCommand>>, kMaxJoints> command_pub_;
  std::array<std::unique_ptr<dds::Subscriber<msg::JointState>>, kMaxJoints> state_sub_;
  std::unique_ptr<dds::Subscriber<msg::SafetyState>> safety_sub_;
};

const char* to_string(LiveOutcome outcome) noexcept;

}  // namespace mrac::commission
