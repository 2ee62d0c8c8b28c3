#pragma once
/// The CANopen master side of the gateway: the bus, one DriveProxy and SDO client per drive,
/// the master heartbeat, bring-up (NMT + SDO configuration) and the per-cycle frame I/O.
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "mrac/can/can_bus.hpp"
#include "mrac/drive/drive_params.hpp"
#include "mrac/drive/drive_proxy.hpp"
#include "mrac/gateway/parameter_audit.hpp"
#include "mrac/msg/wire.hpp"
#include "mrac/safety/safety_types.hpp"

namespace mrac::gateway {

inline constexpr int kDriveCount = wire::kJointCount;  ///< nodes 1..kDriveCount
inline constexpr std::uint8_t kMasterNodeId = 0x7F;

/// One SDO read of the parameter audit every this long (72 objects, default mapping: 3.6 s).
inline constexpr std::int64_t kAuditInterval_ns = 50'000'000;

struct BusMasterStats {
  std::uint64_t frames_sent = 0, frames_received = 0, unknown_frames = 0, bad_frames = 0;
  std::uint64_t send_errors = 0;
  std::uint64_t foreign_master_frames = 0;  ///< RPDOs or SDO requests the gateway did not send
};

/// Something on the bus that makes the drives untrustworthy until a reset: the first one
/// found stays until take_finding().
struct BusFinding {
  safety::Reason reason = safety::Reason::kNone;
  int node = 0;             ///< 0 when no single drive
  std::uint16_t index = 0;  ///< object, for a parameter finding
  std::uint8_t sub_index = 0;
  std::uint32_t expected = 0, value = 0;
  std::uint32_t cob_id = 0;  ///< for another master's frame
};

class BusMaster {
 public:
  BusMaster(std::unique_ptr<can::CanBus> bus, const drive::DriveParams& drives,
            drive::Mapping mapping);

  /// NMT reset communication, wait for the boot-up of every drive, configure each by SDO
  /// (0x1017, 0x1016, 0x6007, 0x605A; reads 0x2000), read back what it wrote, the PDO mappings
  /// and the identity (0x1018), then NMT start. Arms the parameter audit. Set-up code.
  Result<void> bring_up(std::int64_t timeout_ns);
  /// Brings up again the drives that booted since their bring-up (a power cycle, a restarted
  /// simulator). A drive with another identity than before is refused. Set-up code: blocks
  /// for a few SDO round trips per drive; call it only while the drives are stopped.
  Result<void> bring_up_rebooted();
  /// True when drive `index` sent a boot-up since its bring-up.
  bool rebooted(int index) const noexcept;
  /// The first finding since the last call, then none until a new one. Real-time.
  BusFinding take_finding() noexcept;

  /// Sends SYNC (and the master heartbeat when due). Returns the send time (realtime ns).
  /// Real-time: no allocation, locks or I/O other than the bus.
  std::int64_t send_sync() noexcept;
  /// Receives until every mapped TPDO of this cycle arrived or `until_monotonic_ns`.
  /// Handles heartbeats and EMCY on the way, then closes the cycle on every proxy.
  /// Real-time.
  void collect_tpdos(std::int64_t until_monotonic_ns) noexcept;
  /// Drains whatever is queued without waiting. Real-time.
  void poll() noexcept;
  /// Between cycles (the wait for the DDS peers before cycle 1, a lock-step wait for the
  /// commands): the master heartbeat when due, so that the drives' heartbeat consumers
  /// (0x1016) do not time out, then poll(). Real-time.
  void keep_alive() noexcept;
  /// Sends one RPDO per drive (default mapping) or the packed frames, in one batch, plus the
  /// SYNC of the next cycle when `then_sync`; returns that SYNC's stamp (realtime ns) or 0.
  /// Real-time.
  std::int64_t send_commands(const std::array<std::uint16_t, kDriveCount>& controlwords,
                             const std::array<std::int16_t, kDriveCount>& voltages_mv,
                             bool then_sync) noexcept;

  drive::DriveProxy& proxy(int index) noexcept { return proxies_[static_cast<std::size_t>(index)]; }
  const drive::DriveProxy& proxy(int index) const noexcept {
    return proxies_[static_cast<std::size_t>(index)];
  }
  /// Encoder resolution of drive `index` (read from 0x2000 at bring-up).
  double resolution_deg(int index) const noexcept {
    return resolution_deg_[static_cast<std::size_t>(index)];
  }
  /// True when every mapped TPDO of drive `index` arrived this cycle.
  bool fresh(int index) const noexcept { return proxy(index).gap_cycles() == 0; }
  can::BusStats bus_stats() const noexcept { return bus_->stats(); }
  const gateway::ParameterAudit& audit() const noexcept { return audit_; }
  const BusMasterStats& stats() const noexcept { return stats_; }
  std::int64_t last_sync_monotonic_ns() const noexcept { return last_sync_mono_ns_; }

 private:
  void dispatch(const can::CanFrame& frame, std::int64_t now_ns) noexcept;
  bool all_tpdos_in() const noexcept;
  void heartbeat_if_due(std::int64_t now_ns) noexcept;
  Result<std::uint32_t> sdo_transfer(int index, bool write, std::uint16_t object, std::uint8_t sub,
                                     std::uint32_t value, std::uint8_t size);
  void send_batch() noexcept;
  Result<void> configure_node(int index);
  Result<void> verify(int index, std::uint16_t object, std::uint8_t sub, std::uint32_t expected);
  void find(const BusFinding& finding) noexcept;
  void check_drive(int index) noexcept;

  std::unique_ptr<can::CanBus> bus_;
  drive::DriveParams params_;
  drive::Mapping mapping_;
  std::vector<drive::DriveProxy> proxies_;
  std::array<double, kDriveCount> resolution_deg_{};
  std::array<std::uint32_t, kDriveCount> tpdo_seen_{};
  std::array<can::CanFrame, 16> batch_{};
  std::size_t batch_size_ = 0;
  std::int64_t next_heartbeat_ns_ = 0;
  std::int64_t last_sync_mono_ns_ = 0;
  BusMasterStats stats_;
  ParameterAudit audit_;
  bool audit_armed_ = false;
  std::array<std::uint64_t, kDriveCount> boots_at_bring_up_{};
  std::array<bool, kDriveCount> seen_operational_{};
  std::array<std::array<std::uint32_t, 4>, kDriveCount> identity_{};  ///< 0x1018 sub 1-4
  std::array<bool, kDriveCount> identity_known_{};
  BusFinding finding_;
};

}  // namespace mrac::gateway
