#include "bus_master.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <thread>

#include "mrac/common/clock.hpp"
#include "mrac/drive/cia301.hpp"
#include "mrac/drive/sdo_client.hpp"

namespace mrac::gateway {
namespace {

using drive::CobType;

constexpr std::uint32_t kMicroDegPerDeg = 1'000'000;

std::uint8_t node_of(int index) { return static_cast<std::uint8_t>(index + 1); }

}  // namespace

BusMaster::BusMaster(std::unique_ptr<can::CanBus> bus, const drive::DriveParams& drives,
                     drive::Mapping mapping)
    : bus_(std::move(bus)), params_(drives), mapping_(mapping) {
  proxies_.reserve(kDriveCount);
  for (int i = 0; i < kDriveCount; ++i) {
    proxies_.emplace_back(node_of(i), mapping);
  }
}

void BusMaster::send_batch() noexcept {
  if (batch_size_ == 0) {
    return;
  }
  if (bus_->send_batch(std::span<const can::CanFrame>(batch_.data(), batch_size_)) ==
      can::BusStatus::kOk) {
    stats_.frames_sent += batch_size_;
  } else {
    ++stats_.send_errors;
  }
  batch_size_ = 0;
}

void BusMaster::heartbeat_if_due(std::int64_t now_ns) noexcept {
  if (now_ns < next_heartbeat_ns_ || batch_size_ >= batch_.size()) {
    return;
  }
  batch_[batch_size_++] = drive::encode_heartbeat(kMasterNodeId, drive::NmtState::kOperational);
  next_heartbeat_ns_ = now_ns + static_cast<std::int64_t>(params_.master_heartbeat_producer_ms) *
                                    1'000'000;
}

void BusMaster::dispatch(const can::CanFrame& frame, std::int64_t now_ns) noexcept {
  ++stats_.frames_received;
  if (!drive::is_classic_data(frame)) {
    ++stats_.bad_frames;
    return;
  }
  const drive::CobId cob = drive::classify(frame.id);
  if (cob.node_id < 1 || cob.node_id > kDriveCount) {
    if (!(cob.type == CobType::kHeartbeat && cob.node_id == kMasterNodeId)) {
      ++stats_.unknown_frames;
    }
    return;
  }
  const auto index = static_cast<std::size_t>(cob.node_id - 1);
  const drive::RxResult result = proxies_[index].handle(frame, now_ns);
  if (result == drive::RxResult::kAccepted) {
    if (cob.type == CobType::kTpdo1) {
      tpdo_seen_[index] |= 1U;
    } else if (cob.type == CobType::kTpdo2) {
      tpdo_seen_[index] |= 2U;
    }
  } else if (result == drive::RxResult::kIgnored) {
    if (cob.type != CobType::kSdoResponse && cob.type != CobType::kRpdo1 &&
        cob.type != CobType::kSdoRequest) {
      ++stats_.unknown_frames;
    }
  } else {
    ++stats_.bad_frames;
  }
}

bool BusMaster::all_tpdos_in() const noexcept {
  const std::uint32_t expected = mapping_ == drive::Mapping::kDefault ? 3U : 1U;
  for (const auto seen : tpdo_seen_) {
    if (seen != expected) {
      return false;
    }
  }
  return true;
}

std::int64_t BusMaster::send_sync() noexcept {
  const std::int64_t now = monotonic_ns();
  tpdo_seen_.fill(0);
  heartbeat_if_due(now);
  batch_[batch_size_++] = drive::encode_sync();
  const std::int64_t stamp = realtime_ns();
  last_sync_mono_ns_ = now;
  send_batch();
  return stamp;
}

void BusMaster::collect_tpdos(std::int64_t until_monotonic_ns) noexcept {
  can::ReceivedFrame received;
  while (!all_tpdos_in()) {
    const std::int64_t now = monotonic_ns();
    if (now >= until_monotonic_ns) {
      break;
    }
    if (bus_->receive(received, std::chrono::nanoseconds(until_monotonic_ns - now)) !=
        can::BusStatus::kOk) {
      continue;
    }
    dispatch(received.frame, monotonic_ns());
  }
  poll();
  for (auto& proxy : proxies_) {
    proxy.close_cycle();
  }
}

void BusMaster::poll() noexcept {
  can::ReceivedFrame received;
  while (bus_->receive(received, std::chrono::nanoseconds(0)) == can::BusStatus::kOk) {
    dispatch(received.frame, monotonic_ns());
  }
}

std::int64_t BusMaster::send_commands(const std::array<std::uint16_t, kDriveCount>& controlwords,
                              const std::array<std::int16_t, kDriveCount>& voltages_mv,
                              bool then_sync) noexcept {
  if (mapping_ == drive::Mapping::kDefault) {
    for (int i = 0; i < kDriveCount; ++i) {
      const auto k = static_cast<std::size_t>(i);
      batch_[batch_size_++] = drive::encode_rpdo1(node_of(i), {controlwords[k], voltages_mv[k]});
    }
  } else {
    for (int i = 0; i < kDriveCount; ++i) {
      const auto k = static_cast<std::size_t>(i);
      if (proxies_[k].controlword_changed() ||
          !proxies_[k].reached(drive::DriveRequest::kEnableOperation)) {
        batch_[batch_size_++] = drive::encode_controlword_rpdo(node_of(i), controlwords[k]);
      }
    }
    batch_[batch_size_++] = drive::encode_packed_rpdo(voltages_mv);
  }
  if (then_sync) {
    return send_sync();  // one datagram: this cycle's RPDOs, then the next SYNC
  }
  heartbeat_if_due(monotonic_ns());
  send_batch();
  return 0;
}

Result<std::uint32_t> BusMaster::sdo_transfer(int index, bool write, std::uint16_t object,
                                              std::uint8_t sub, std::uint32_t value,
                                              std::uint8_t size) {
  drive::SdoClient client(node_of(index),
                          static_cast<std::int64_t>(params_.sdo_timeout_ms) * 1'000'000);
  for (int attempt = 1; attempt <= 3; ++attempt) {
    const std::int64_t now = monotonic_ns();
    auto request = write ? client.write(object, sub, value, size, now) : client.read(object, sub, now);
    if (!request || bus_->send(*request) != can::BusStatus::kOk) {
      return fail("cannot send an SDO request to node " + std::to_string(index + 1));
    }
    can::ReceivedFrame received;
    while (client.busy()) {
      heartbeat_if_due(monotonic_ns());
      send_batch();
      if (bus_->receive(received, std::chrono::milliseconds(5)) == can::BusStatus::kOk) {
        const drive::CobId cob = drive::classify(received.frame.id);
        if (cob.type == CobType::kSdoResponse && cob.node_id == node_of(index)) {
          client.handle(received.frame);
        } else {
          dispatch(received.frame, monotonic_ns());
        }
      }
      if (auto abort = client.tick(monotonic_ns())) {
        bus_->send(*abort);
      }
    }
    if (client.status() == drive::SdoClientStatus::kDone) {
      return write ? value : client.value();
    }
    if (client.status() == drive::SdoClientStatus::kAborted) {
      char text[96];
      std::snprintf(text, sizeof(text),
                    "node %d aborted the SDO transfer of object 0x%04X with abort code 0x%08X",
                    index + 1, static_cast<unsigned>(object),
                    static_cast<unsigned>(client.abort_code()));
      return fail(text);
    }
    spdlog::warn("SDO to node {} timed out (attempt {} of 3)", index + 1, attempt);
  }
  return fail("node " + std::to_string(index + 1) + " does not answer SDO requests");
}

Result<void> BusMaster::bring_up(std::int64_t timeout_ns) {
  const std::int64_t deadline = monotonic_ns() + timeout_ns;
  // Every drive reports a boot-up after a reset of its communication.
  std::array<std::uint64_t, kDriveCount> boots{};
  for (int i = 0; i < kDriveCount; ++i) {
    boots[static_cast<std::size_t>(i)] = proxies_[static_cast<std::size_t>(i)].boot_count();
  }
  std::int64_t next_reset = 0;
  while (true) {
    const std::int64_t now = monotonic_ns();
    bool all_booted = true;
    for (int i = 0; i < kDriveCount; ++i) {
      all_booted &= proxies_[static_cast<std::size_t>(i)].boot_count() >
                    boots[static_cast<std::size_t>(i)];
    }
    if (all_booted) {
      break;
    }
    if (now > deadline) {
      std::string missing;
      for (int i = 0; i < kDriveCount; ++i) {
        if (proxies_[static_cast<std::size_t>(i)].boot_count() <= boots[static_cast<std::size_t>(i)]) {
          missing += (missing.empty() ? "" : ", ") + std::to_string(i + 1);
        }
      }
      return fail("no boot-up heartbeat from drive node(s) " + missing + " on " +
                  std::string(bus_->uri()) + " (is mrac-arm-sim or the arm running?)");
    }
    if (now >= next_reset) {
      bus_->send(drive::encode_nmt(drive::NmtCommand::kResetCommunication, 0));
      next_reset = now + 1'000'000'000;
    }
    can::ReceivedFrame received;
    if (bus_->receive(received, std::chrono::milliseconds(20)) == can::BusStatus::kOk) {
      dispatch(received.frame, monotonic_ns());
    }
  }
  for (int i = 0; i < kDriveCount; ++i) {
    const std::uint32_t consumer =
        (static_cast<std::uint32_t>(kMasterNodeId) << 16) | params_.master_heartbeat_consumer_ms;
    const struct {
      std::uint16_t object;
      std::uint8_t sub;
      std::uint32_t value;
      std::uint8_t size;
    } writes[] = {
        {0x1017, 0, params_.heartbeat_producer_ms, 2},
        {0x1016, 1, consumer, 4},
        {0x6007, 0, static_cast<std::uint16_t>(params_.abort_connection_option), 2},
        {0x605A, 0, static_cast<std::uint16_t>(params_.quick_stop_option), 2},
    };
    for (const auto& w : writes) {
      if (auto ok = sdo_transfer(i, true, w.object, w.sub, w.value, w.size); !ok) {
        return std::unexpected(ok.error());
      }
    }
    auto resolution = sdo_transfer(i, false, 0x2000, 0, 0, 4);
    if (!resolution) {
      return std::unexpected(resolution.error());
    }
    if (*resolution == 0) {
      return fail("drive node " + std::to_string(i + 1) + " reports an encoder resolution of 0");
    }
    resolution_deg_[static_cast<std::size_t>(i)] =
        static_cast<double>(*resolution) / kMicroDegPerDeg;
    spdlog::info("drive {}: configured (heartbeat {} ms, consumer {} ms, 0x6007={}, 0x605A={}), "
                 "encoder {} udeg/count",
                 i + 1, params_.heartbeat_producer_ms, params_.master_heartbeat_consumer_ms,
                 static_cast<int>(params_.abort_connection_option),
                 static_cast<int>(params_.quick_stop_option), *resolution);
  }
  bus_->send(drive::encode_nmt(drive::NmtCommand::kStart, 0));
  return {};
}

}  // namespace mrac::gateway
