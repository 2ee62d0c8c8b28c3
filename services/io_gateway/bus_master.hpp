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

namespace mrac::gateway {

inline constexpr int kDriveCount = 4;
inline constexpr std::uint8_t kMasterNodeId = 0x7F;

struct BusMasterStats {
  std::uint64_t frames_sent = 0, frames_received = 0, unknown_frames = 0, bad_frames = 0;
  std::uint64_t send_errors = 0;
};

class BusMaster {
 public:
  BusMaster(std::unique_ptr<can::CanBus> bus, const drive::DriveParams& drives,
            drive::Mapping mapping);

  /// NMT reset communication, wait for the boot-up of every drive, configure each by SDO
  /// (0x1017, 0x1016, 0x6007, 0x605A; reads 0x2000), then NMT start. Set-up code.
  Result<void> bring_up(std::int64_t timeout_ns);

  /// Sends SYNC (and the master heartbeat when due). Returns the send time (realtime ns).
  /// Real-time: no allocation, locks or I/O other than the bus.
  std::int64_t send_sync() noexcept;
  /// Receives until every mapped TPDO of this cycle arrived or `until_monotonic_ns`.
  /// Handles heartbeats and EMCY on the way, then closes the cycle on every proxy.
  /// Real-time.
  void collect_tpdos(std::int64_t until_monotonic_ns) noexcept;
  /// Drains whatever is queued without waiting. Real-time.
  void poll() noexcept;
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
  const BusMasterStats& stats() const noexcept { return stats_; }
  std::int64_t last_sync_monotonic_ns() const noexcept { return last_sync_mono_ns_; }

 private:
  void dispatch(const can::CanFrame& frame, std::int64_t now_ns) noexcept;
  bool all_tpdos_in() const noexcept;
  void heartbeat_if_due(std::int64_t now_ns) noexcept;
  Result<std::uint32_t> sdo_transfer(int index, bool write, std::uint16_t object,
                                     std::uint8_t sub, std::uint32_t value, std::uint8_t size);
  void send_batch() noexcept;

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
};

}  // namespace mrac::gateway
