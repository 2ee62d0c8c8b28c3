#pragma once
/// mrac-gateway: the cycle master. Each cycle: SYNC, read the TPDOs and publish JointState,
/// collect that cycle's JointCommands, send the RPDOs. Obeys the supervisor's SafetyState
/// (IEC 60204-1 stop categories) through a SafetyGate: a missing SafetyState is itself a stop,
/// a stop is latched until a reset the gateway saw itself, and the gateway's own faults
/// (docs/safety.md) latch the same way.
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "bus_master.hpp"
#include "command_inbox.hpp"
#include "drive_change_log.hpp"
#include "mrac/dds/publisher.hpp"
#include "mrac/dds/subscriber.hpp"
#include "mrac/gateway/safety_gate.hpp"
#include "mrac/gateway/stop_policy.hpp"
#include "mrac/msg/wire.hpp"
#include "mrac/rt/latency_stats.hpp"
#include "mrac/rt/periodic_clock.hpp"

namespace mrac::gateway {

struct GatewayConfig {
  double rate_hz = 100.0;
  bool lockstep = false;         ///< next SYNC as soon as every command arrived
  double budget_fraction = 0.8;  ///< real time: commands due this fraction of a period after SYNC
  int max_late_cycles = 3;       ///< a late command is replaced by the last one this often
  double lockstep_timeout_s = 5.0;  ///< lock-step: a missing command aborts the run after this
  int tpdo_gap_cycles = 3;          ///< a longer TPDO gap stops the arm
  double drive_heartbeat_timeout_s = 0.3;
  double safety_timeout_s = 0.2;  ///< no SafetyState this long: stop
  double stop_timeout_s = 0.8;    ///< Cat 1: disable the drives at the latest after this
  double still_velocity_rad_s = 0.01;
  std::uint64_t max_cycles = 0;  ///< 0 = until a signal
  std::string stats_json;        ///< write cycle statistics here at exit
  int expected_controllers =
      wire::kJointCount;         ///< cycling starts once this many JointCommand writers matched
  double peer_timeout_s = 30.0;  ///< ... or after this long (a warning)
  /// Lock-step: cycle 1 waits, as for the controllers, until this participant's JointState
  /// readers matched too (e.g. "mrac-record"), so that what it records does not depend on how
  /// long its discovery took (secured: seconds). Empty: none. Real time: ignored.
  std::string lockstep_observer;
  /// Participant names whose writers count: joint N's controller, and the supervisor. Empty:
  /// "mrac-joint-N" and "mrac-supervisor".
  std::array<std::string, kDriveCount> controller_names{};
  std::string supervisor_name;
  /// Joints with a standby controller: writers of "mrac-joint-N-backup" command joint N too,
  /// when DDS's EXCLUSIVE ownership delivers them (the primary is not alive).
  std::array<bool, kDriveCount> standby{};
  /// A reset (SafetyCommand) stamped further than this from the gateway's clock is stale.
  double reset_max_age_s = 5.0;
};

class GatewayNode {
 public:
  GatewayNode(dds::Participant& participant, BusMaster& bus, const GatewayConfig& config);
  Result<void> configure();
  /// Runs the cycle loop until a signal or max_cycles. Returns the exit code.
  /// The same as start(), cycle() while true, finish().
  int run();

  /// Waits for the controllers, then arms the period clock. Set-up.
  void start();
  /// One cycle: wait for its start (real time), SYNC, TPDOs, JointState, the commands, RPDOs.
  /// False when the run is over (a signal, max_cycles, a lock-step timeout).
  /// Real-time: no allocation, locks or logging, except on a lock-step timeout.
  bool cycle();
  /// Disables the drives and writes the statistics. Returns the exit code.
  int finish();
  std::uint64_t cycles() const noexcept { return cycles_; }
  std::uint64_t late_commands() const noexcept { return late_commands_; }

 private:
  struct JointCounters {
    std::uint64_t late = 0, substituted = 0;
  };

  void publish_states(std::uint64_t seq, std::int64_t sync_stamp_ns) noexcept;
  bool wait_for_commands(std::uint64_t seq, std::int64_t deadline_ns) noexcept;
  void wait_for_peers();
  SafetyInput safety_input() const noexcept;
  void check_faults() noexcept;
  void log_fault_once();
  bool any_drive_rebooted() const noexcept;
  void bring_up_rebooted_drives(std::int64_t now_ns);
  void decide(std::uint64_t seq, Mode mode, std::array<std::uint16_t, kDriveCount>& controlwords,
              std::array<std::int16_t, kDriveCount>& voltages_mv) noexcept;
  bool drive_lost(int index, std::int64_t now_ns) const noexcept;
  void publish_status(std::uint64_t seq) noexcept;
  void shutdown_drives() noexcept;
  void write_stats() const;
  void report_lockstep_timeout(std::uint64_t seq);

  dds::Participant& participant_;
  BusMaster& bus_;
  GatewayConfig config_;
  std::int64_t period_ns_;
  CommandInbox inbox_;
  std::array<JointCounters, kDriveCount> joints_{};
  std::array<msg::JointState, kDriveCount> states_{};
  msg::GatewayStatus status_;

  // The supervisor's SafetyState and the resets, from the listener threads.
  std::atomic<std::uint8_t> safety_state_{wire::kNoSafetyState};
  std::atomic<std::uint8_t> safety_category_{static_cast<std::uint8_t>(wire::StopCategory::kNone)};
  std::atomic<std::int64_t> safety_seen_ns_{0};
  std::atomic<std::uint64_t> safety_writer_{0};
  std::atomic<std::uint64_t> foreign_safety_{0};
  std::atomic<std::uint64_t> reset_id_{0};
  std::atomic<std::int64_t> reset_received_ns_{0};
  const dds::NamedPeers* supervisor_peers_ = nullptr;
  std::array<const dds::NamedPeers*, kDriveCount> controller_peers_{};
  std::array<const dds::NamedPeers*, kDriveCount> backup_peers_{};  ///< null: no standby
  SafetyGate gate_;
  safety::Reason logged_fault_ = safety::Reason::kNone;
  BusFinding last_finding_;
  std::int64_t next_rebring_up_ns_ = 0;
  StopPolicy policy_;
  CycleInput cycle_in_;
  CycleOutput cycle_out_;
  DriveChangeLog drive_log_;
  std::uint64_t cycles_ = 0, missed_cycles_ = 0, late_commands_ = 0, status_seq_ = 0;
  std::int64_t next_status_ns_ = 0;
  std::int64_t window_cycle_cpu_max_ns_ = 0, window_jitter_max_ns_ = 0;
  rt::LatencyStats latency_{1 << 20};          ///< SYNC sent -> last RPDO sent
  rt::LatencyStats jitter_{1 << 20};           ///< cycle start lateness
  rt::LatencyStats cycle_cpu_{1 << 20};        ///< the gateway thread's own CPU time per cycle
  rt::LatencyStats publish_cpu_{1 << 20};      ///< of which in JointState writes
  rt::LatencyStats command_transit_{1 << 20};  ///< JointCommand stamp_ns -> gateway receive

  std::optional<rt::PeriodicClock> clock_;
  std::uint64_t seq_ = 0;
  std::int64_t next_sync_stamp_ = 0;  ///< lock-step: SYNC already sent with the last RPDOs
  int exit_code_ = 0;
  std::array<std::uint16_t, kDriveCount> controlwords_{};
  std::array<std::int16_t, kDriveCount> voltages_{};

  /// One JointState writer per joint, each in its joint's partition (TopicQos::partition).
  std::array<std::unique_ptr<dds::Publisher<msg::JointState>>, kDriveCount> state_pubs_;
  std::unique_ptr<dds::Publisher<msg::GatewayStatus>> status_pub_;
  /// One per joint, in partition jointN (docs/security.md).
  std::array<std::unique_ptr<dds::Subscriber<msg::JointCommand>>, kDriveCount> command_subs_;
  std::unique_ptr<dds::Subscriber<msg::SafetyState>> safety_sub_;
  std::unique_ptr<dds::Subscriber<msg::SafetyCommand>> reset_sub_;
};

}  // namespace mrac::gateway
