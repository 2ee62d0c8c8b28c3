#pragma once
/// What the gateway asks of each drive this cycle, given the mode (SafetyGate), the commands
/// that arrived and the drives' states (docs/safety.md, "How the gateway executes a stop"):
/// the late-command substitution, the controller-lost quick stop, the category 0/1/2 stops,
/// the bus-fault stop and fault resets. Pure: time comes in as an argument.
#include <array>
#include <cstdint>
#include <optional>

#include "mrac/drive/drive_proxy.hpp"
#include "mrac/gateway/safety_gate.hpp"
#include "mrac/msg/wire.hpp"

namespace mrac::gateway {

inline constexpr int kJointCount = wire::kJointCount;

struct StopPolicyConfig {
  int max_late_cycles = 3;                     ///< a late command is replaced this often in a row
  std::int64_t stop_timeout_ns = 800'000'000;  ///< Cat 1: disable the drives at the latest then
  double still_velocity_rad_s = 0.01;          ///< Cat 1: every joint slower than this is still
};

struct JointCycleInput {
  bool command_arrived = false;
  std::int16_t command_mv = 0;
  std::optional<drive::DriveState> drive_state;  ///< nullopt before the drive's first TPDO
  double velocity_rad_s = 0.0;
  bool lost = false;  ///< TPDO gap or heartbeat timeout (drive_lost())
};

struct CycleInput {
  std::int64_t now_ns = 0;
  Mode mode = Mode::kHold;
  std::array<JointCycleInput, kJointCount> joints{};
};

struct JointCycleOutput {
  drive::DriveRequest request = drive::DriveRequest::kDisableVoltage;
  std::int16_t voltage_mv = 0;
  bool late = false;         ///< no command although the drive is enabled
  bool substituted = false;  ///< the previous command was applied instead
};

struct CycleOutput {
  std::array<JointCycleOutput, kJointCount> joints{};
};

/// A drive the gateway lost: more than `max_gap_cycles` cycles without its TPDOs, or no
/// heartbeat for longer than `heartbeat_timeout_ns`. Never seen yet is not lost.
constexpr bool drive_lost(bool seen, std::uint32_t gap_cycles, int max_gap_cycles,
                          std::optional<std::int64_t> heartbeat_age_ns,
                          std::int64_t heartbeat_timeout_ns) noexcept {
  return seen && (static_cast<int>(gap_cycles) > max_gap_cycles ||
                  (heartbeat_age_ns && *heartbeat_age_ns > heartbeat_timeout_ns));
}

class StopPolicy {
 public:
  explicit StopPolicy(const StopPolicyConfig& config) noexcept : config_(config) {}

  /// One cycle's decisions. Real-time: no allocation.
  void step(const CycleInput& in, CycleOutput& out) noexcept;

  /// A lost drive stops every joint until the next RUNNING begins.
  bool bus_fault() const noexcept { return bus_fault_; }
  bool controller_lost(int joint_index) const noexcept {
    return joints_[static_cast<std::size_t>(joint_index)].controller_lost;
  }
  /// Cat 1: every joint is still (or the timeout passed), the drives are being shut down.
  bool stop_done() const noexcept { return stop_done_; }
  Mode mode() const noexcept { return mode_; }

 private:
  struct JointMemory {
    std::int16_t last_mv = 0;
    int late_in_row = 0;
    bool controller_lost = false;
    bool enabled_in_run = false;  ///< Operation enabled since this RUNNING began
  };
  void enter(Mode mode, std::int64_t now_ns) noexcept;
  static bool all_still(const CycleInput& in, double still_rad_s) noexcept;

  StopPolicyConfig config_;
  std::array<JointMemory, kJointCount> joints_{};
  Mode mode_ = Mode::kHold;
  std::int64_t stop_started_ns_ = 0;
  bool stop_done_ = false;
  bool bus_fault_ = false;
};

}  // namespace mrac::gateway
