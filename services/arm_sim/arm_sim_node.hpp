#pragma once
/// mrac-arm-sim: wires a CAN bus (SocketCAN or CAN-ETH) and the wall clock to the pure
/// ArmSimCore. SYNC drives the physics; without SYNC for sync_timeout_ms the arm free-runs in
/// real time on the drives' outputs (in lock-step only once the master is lost, or after a
/// backstop: sync_timeout.hpp). Counts every frame by kind and logs a summary.
#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>

#include "arm_sim_core.hpp"
#include "count_bursts.hpp"
#include "mrac/can/can_bus.hpp"
#include "mrac/can/faulty_bus.hpp"
#include "sync_timeout.hpp"

namespace mrac::arm_sim {

/// Faults the simulator injects itself: a bad bus, an EMCY from a drive (docs/safety.md).
struct FaultInjection {
  std::uint64_t seed = 1;
  double drop_tpdo_percent = 0.0;   ///< each TPDO is dropped with this probability, in %
  std::optional<double> emcy_at_s;  ///< drive `emcy_node` faults (EMCY 0x8210) at this time
  std::uint8_t emcy_node = 1;
  std::optional<double> stop_after_s;  ///< the drives fall silent (send nothing) from then on
  std::optional<double> tamper_at_s;   ///< drive `tamper_node`'s 0x6007 set to 0 by another client
  std::uint8_t tamper_node = 2;
  /// An RPDO to drive 1 that the gateway did not send appears on the bus (another master).
  std::optional<double> other_master_at_s;
  /// Applied by a FaultyBus to every frame sent (drop, corrupt, DLC, duplicate, delay, ...).
  std::optional<can::FaultConfig> tx_faults;
};

struct NodeConfig {
  CoreConfig core;
  std::string bus_uri = "caneth:11898@127.0.0.1:11899";
  std::string bus_log;           ///< candump -L file, "" = none
  std::uint64_t max_cycles = 0;  ///< SYNC periods, 0 = unlimited
  double timeout_s = 0.0;        ///< 0 = none
  SyncTimeoutConfig sync;
  double stats_interval_s = 10.0;  ///< periodic counts in the log
  FaultInjection faults;
};

/// Counters of the node beyond the core's frame counts.
struct NodeCounts {
  std::uint64_t tpdo_dropped = 0;  ///< by --drop-tpdo-percent
  std::uint64_t muted_frames = 0;  ///< not sent after --stop-after-s
  std::uint64_t free_run_episodes = 0;
  std::uint64_t skipped_periods = 0;  ///< free-run periods dropped after a long stall
};

class ArmSimNode {
 public:
  explicit ArmSimNode(NodeConfig config);

  /// Creates the core and opens the bus (with its log and fault shim). Set-up only.
  Result<void> configure();
  /// Runs until a stop signal, --max-cycles or --timeout; logs the summary. Returns the exit
  /// code (0).
  int run();

  /// One line: cycles, frames in and out, bad frames by kind, injected faults.
  std::string summary() const;

 private:
  void process(const can::ReceivedFrame& received) noexcept;
  void run_sync_cycle(std::int64_t now_ns) noexcept;
  void free_run_if_due(std::int64_t now_ns) noexcept;
  void inject_faults(std::int64_t now_ns) noexcept;
  /// Sends the drives' queued frames in one batch (TPDOs dropped as injected).
  void flush(bool drop_tpdos) noexcept;
  void log_drive_changes() noexcept;
  /// The counts every --stats-interval-s when they changed (warn when bad frames came in).
  void log_stats_if_due(std::int64_t now_ns);
  /// A warning when datagrams from a sender other than the bus peer start arriving, a line
  /// with their number when they stop: once per burst, not per datagram.
  void log_foreign_datagrams(std::int64_t now_ns);
  bool max_cycles_reached() const noexcept {
    return config_.max_cycles != 0 && core_->sync_periods() >= config_.max_cycles;
  }
  /// A drive's heartbeat consumer timed out since the last SYNC (it watched the master then).
  bool master_lost() const noexcept;
  /// How long SYNC may stay away now (sync_quiet_allowed_ns).
  std::int64_t sync_quiet_allowed_ns() const noexcept;
  /// Time the loop may wait for a frame before it must tick, free-run or inject a fault.
  std::int64_t wait_budget_ns(std::int64_t now_ns) const noexcept;
  /// When the next fault injection is due (monotonic ns), INT64_MAX when none is pending.
  std::int64_t next_injection_ns() const noexcept;

  NodeConfig config_;
  std::optional<ArmSimCore> core_;
  std::unique_ptr<can::CanBus> bus_;
  const can::FaultyBus* faulty_bus_ = nullptr;  // owned through bus_
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> percent_{0.0, 100.0};
  std::array<drive::CanFrame, kMaxTxFrames> tx_{};
  NodeCounts counts_;

  std::int64_t start_ns_ = 0;
  std::int64_t period_ns_ = 0;
  std::int64_t last_sync_ns_ = 0;
  std::int64_t physics_ns_ = 0;  ///< wall time the free-running physics has reached
  bool free_running_ = false;
  bool seen_sync_ = false;
  std::array<bool, kDriveCount> monitoring_at_sync_{};  ///< heartbeat consumer on at last SYNC
  bool muted_ = false;
  bool emcy_injected_ = false;
  bool tampered_ = false;
  bool other_master_sent_ = false;

  struct SeenDrive {
    drive::NmtState nmt = drive::NmtState::kBootUp;
    drive::DriveState state = drive::DriveState::kNotReadyToSwitchOn;
    std::uint16_t emcy = 0;
    std::uint8_t error_register = 0;
  };
  std::array<SeenDrive, kDriveCount> seen_{};
  std::int64_t next_stats_ns_ = 0;
  std::uint64_t logged_frames_ = 0;
  std::uint64_t logged_bad_ = 0;
  CountBursts foreign_bursts_;
  std::int64_t change_window_start_ns_ = 0;
  int changes_logged_in_window_ = 0;
  std::uint64_t changes_not_logged_ = 0;
};

}  // namespace mrac::arm_sim
