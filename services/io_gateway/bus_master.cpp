#include "bus_master.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <thread>
#include <utility>
#include <vector>

#include "mrac/common/clock.hpp"
#include "mrac/common/units.hpp"
#include "mrac/drive/cia301.hpp"
#include "mrac/drive/sdo_client.hpp"

namespace mrac::gateway {
namespace {

using drive::CobType;

constexpr std::uint32_t kMicroDegPerDeg = 1'000'000;
// An SDO request is sent this many times before the node counts as not answering; its answer
// is polled for in slices of kSdoPollSlice (the master heartbeat goes on in between).
constexpr int kSdoAttempts = 3;
constexpr auto kSdoPollSlice = std::chrono::milliseconds(5);
// Bring-up: NMT Reset Communication again this often until every drive's boot-up heartbeat is
// seen, polling the bus in slices of kBootPollSlice.
constexpr std::int64_t kNmtResetRetry_ns = 1'000'000'000;
constexpr auto kBootPollSlice = std::chrono::milliseconds(20);

std::uint8_t node_of(int index) { return static_cast<std::uint8_t>(index + 1); }

}  // namespace

BusMaster::BusMaster(std::unique_ptr<can::CanBus> bus, const drive::DriveParams& drives,
                     drive::Mapping mapping)
    : bus_(std::move(bus)),
      params_(drives),
      mapping_(mapping),
      audit_(kAuditInterval_ns, ns_from_ms(drives.sdo_timeout_ms)) {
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
  next_heartbeat_ns_ = now_ns + ns_from_ms(params_.master_heartbeat_producer_ms);
}

void BusMaster::find(const BusFinding& finding) noexcept {
  if (finding_.reason == safety::Reason::kNone) {
    finding_ = finding;
  }
}

BusFinding BusMaster::take_finding() noexcept { return std::exchange(finding_, BusFinding{}); }

bool BusMaster::rebooted(int index) const noexcept {
  const auto k = static_cast<std::size_t>(index);
  return proxies_[k].boot_count() > boots_at_bring_up_[k];
}

// A boot-up, or a heartbeat that left Operational, after bring-up: the drive restarted and
// lost its configuration, or something else switched its NMT state.
void BusMaster::check_drive(int index) noexcept {
  const auto k = static_cast<std::size_t>(index);
  const auto& proxy = proxies_[k];
  if (rebooted(index)) {
    find({.reason = safety::Reason::kDriveRebooted, .node = index + 1});
    return;
  }
  const bool operational = proxy.nmt_state() == drive::NmtState::kOperational;
  if (operational) {
    seen_operational_[k] = true;
  } else if (seen_operational_[k]) {
    find({.reason = safety::Reason::kDriveRebooted,
          .node = index + 1,
          .value = proxy.nmt_state() ? static_cast<std::uint32_t>(*proxy.nmt_state()) : 0U});
  }
}

void BusMaster::dispatch(const can::CanFrame& frame, std::int64_t now_ns) noexcept {
  ++stats_.frames_received;
  if (!drive::is_classic_data(frame)) {
    ++stats_.bad_frames;
    return;
  }
  const drive::CobId cob = drive::classify(frame.id);
  // This master never receives its own frames (SocketCAN does not loop them back to the
  // sending socket; CAN-ETH is point to point): an RPDO or an SDO request is another master.
  if (cob.type == CobType::kRpdo1 || cob.type == CobType::kSdoRequest) {
    ++stats_.foreign_master_frames;
    find({.reason = safety::Reason::kAnotherMaster,
          .node = cob.node_id <= kDriveCount ? cob.node_id : 0,
          .cob_id = frame.id});
    return;
  }
  if (cob.type == CobType::kSdoResponse && audit_armed_) {
    const gateway::AuditFinding found = audit_.on_response(frame);
    if (found.event == gateway::AuditEvent::kMismatch) {
      find({.reason = found.entry.reason,
            .node = found.entry.node_id,
            .index = found.entry.index,
            .sub_index = found.entry.sub_index,
            .expected = found.entry.expected,
            .value = found.value});
    }
    if (found.event != gateway::AuditEvent::kNone) {
      return;
    }
  }
  if (cob.node_id < 1 || cob.node_id > kDriveCount) {
    if (!(cob.type == CobType::kHeartbeat && cob.node_id == kMasterNodeId)) {
      ++stats_.unknown_frames;
    }
    return;
  }
  const auto index = static_cast<std::size_t>(cob.node_id - 1);
  const drive::RxResult result = proxies_[index].handle(frame, now_ns);
  if (result == drive::RxResult::kAccepted && cob.type == CobType::kHeartbeat && audit_armed_) {
    check_drive(static_cast<int>(index));
  }
  if (result == drive::RxResult::kAccepted) {
    if (cob.type == CobType::kTpdo1) {
      tpdo_seen_[index] |= 1U;
    } else if (cob.type == CobType::kTpdo2) {
      tpdo_seen_[index] |= 2U;
    }
  } else if (result == drive::RxResult::kIgnored) {
    if (cob.type != CobType::kSdoResponse) {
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
  if (audit_armed_) {
    if (const auto request = audit_.next_request(now)) {
      batch_[batch_size_++] = *request;
    }
  }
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
  if (audit_armed_) {
    const gateway::AuditFinding found = audit_.tick(monotonic_ns());
    if (found.event == gateway::AuditEvent::kNoAnswer) {
      find({.reason = safety::Reason::kDriveParameter,
            .node = found.entry.node_id,
            .index = found.entry.index,
            .sub_index = found.entry.sub_index,
            .expected = found.entry.expected});
    }
  }
}

void BusMaster::poll() noexcept {
  can::ReceivedFrame received;
  while (bus_->receive(received, std::chrono::nanoseconds(0)) == can::BusStatus::kOk) {
    dispatch(received.frame, monotonic_ns());
  }
}

void BusMaster::keep_alive() noexcept {
  heartbeat_if_due(monotonic_ns());
  send_batch();
  poll();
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
  drive::SdoClient client(node_of(index), ns_from_ms(params_.sdo_timeout_ms));
  for (int attempt = 1; attempt <= kSdoAttempts; ++attempt) {
    const std::int64_t now = monotonic_ns();
    auto request =
        write ? client.write(object, sub, value, size, now) : client.read(object, sub, now);
    if (!request || bus_->send(*request) != can::BusStatus::kOk) {
      return fail("cannot send an SDO request to node " + std::to_string(index + 1));
    }
    can::ReceivedFrame received;
    while (client.busy()) {
      heartbeat_if_due(monotonic_ns());
      send_batch();
      if (bus_->receive(received, kSdoPollSlice) == can::BusStatus::kOk) {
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
    spdlog::warn("SDO to node {} timed out (attempt {} of {})", index + 1, attempt, kSdoAttempts);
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
      all_booted &=
          proxies_[static_cast<std::size_t>(i)].boot_count() > boots[static_cast<std::size_t>(i)];
    }
    if (all_booted) {
      break;
    }
    if (now > deadline) {
      std::string missing;
      for (int i = 0; i < kDriveCount; ++i) {
        if (proxies_[static_cast<std::size_t>(i)].boot_count() <=
            boots[static_cast<std::size_t>(i)]) {
          missing += (missing.empty() ? "" : ", ") + std::to_string(i + 1);
        }
      }
      return fail("no boot-up heartbeat from drive node(s) " + missing + " on " +
                  std::string(bus_->uri()) + " (is mrac-arm-sim or the arm running?)");
    }
    if (now >= next_reset) {
      bus_->send(drive::encode_nmt(drive::NmtCommand::kResetCommunication, 0));
      next_reset = now + kNmtResetRetry_ns;
    }
    can::ReceivedFrame received;
    if (bus_->receive(received, kBootPollSlice) == can::BusStatus::kOk) {
      dispatch(received.frame, monotonic_ns());
    }
  }
  for (int i = 0; i < kDriveCount; ++i) {
    if (auto ok = configure_node(i); !ok) {
      return ok;
    }
  }
  bus_->send(drive::encode_nmt(drive::NmtCommand::kStart, 0));
  audit_armed_ = true;
  return {};
}

Result<void> BusMaster::bring_up_rebooted() {
  for (int i = 0; i < kDriveCount; ++i) {
    if (!rebooted(i)) {
      continue;
    }
    spdlog::warn("drive {} booted again since its bring-up: configuring it again", i + 1);
    if (auto ok = configure_node(i); !ok) {
      return ok;
    }
    bus_->send(drive::encode_nmt(drive::NmtCommand::kStart, node_of(i)));
  }
  finding_ = {};
  return {};
}

Result<void> BusMaster::verify(int index, std::uint16_t object, std::uint8_t sub,
                               std::uint32_t expected) {
  auto value = sdo_transfer(index, false, object, sub, 0, 0);
  if (!value) {
    return std::unexpected(value.error());
  }
  if (*value != expected) {
    char text[128];
    std::snprintf(text, sizeof(text),
                  "drive node %d: object 0x%04X sub %u reads back 0x%X, expected 0x%X", index + 1,
                  static_cast<unsigned>(object), static_cast<unsigned>(sub),
                  static_cast<unsigned>(*value), static_cast<unsigned>(expected));
    return fail(text);
  }
  return {};
}

// Writes the drive's communication and safety parameters, reads them back with its PDO
// mappings and identity, and (re)fills its rows of the audit.
Result<void> BusMaster::configure_node(int i) {
  const auto k = static_cast<std::size_t>(i);
  const auto node = node_of(i);
  const std::uint32_t consumer =
      (static_cast<std::uint32_t>(kMasterNodeId) << 16) | params_.master_heartbeat_consumer_ms;
  const AuditEntry writes[] = {
      {node, 0x1017, 0, params_.heartbeat_producer_ms},
      {node, 0x1016, 1, consumer},
      {node, 0x6007, 0, static_cast<std::uint16_t>(params_.abort_connection_option)},
      {node, 0x605A, 0, static_cast<std::uint16_t>(params_.quick_stop_option)},
  };
  const std::uint8_t sizes[] = {2, 4, 2, 2};
  audit_.remove_node(node);
  for (std::size_t w = 0; w < std::size(writes); ++w) {
    const auto& e = writes[w];
    if (auto ok = sdo_transfer(i, true, e.index, e.sub_index, e.expected, sizes[w]); !ok) {
      return std::unexpected(ok.error());
    }
  }
  std::vector<AuditEntry> checked(std::begin(writes), std::end(writes));
  for (const auto& object : drive::pdo_mapping_objects(mapping_)) {
    checked.push_back({node, object.index, 0, object.count});
    for (std::uint8_t e = 0; e < object.count; ++e) {
      checked.push_back({node, object.index, static_cast<std::uint8_t>(e + 1), object.entries[e]});
    }
  }
  std::array<std::uint32_t, 4> identity{};
  for (std::uint8_t sub = 1; sub <= 4; ++sub) {
    auto value = sdo_transfer(i, false, 0x1018, sub, 0, 0);
    if (!value) {
      return std::unexpected(value.error());
    }
    identity[sub - 1U] = *value;
  }
  if (identity_known_[k] && identity != identity_[k]) {
    char text[256];
    std::snprintf(text, sizeof(text),
                  "drive node %d has another identity than at its first bring-up (vendor 0x%X "
                  "product 0x%X serial %u, was serial %u): a replaced drive needs a restart of the "
                  "gateway",
                  i + 1, static_cast<unsigned>(identity[0]), static_cast<unsigned>(identity[1]),
                  static_cast<unsigned>(identity[3]), static_cast<unsigned>(identity_[k][3]));
    return fail(text);
  }
  identity_[k] = identity;
  identity_known_[k] = true;
  for (std::uint8_t sub = 1; sub <= 4; ++sub) {
    checked.push_back({node, 0x1018, sub, identity[sub - 1U], safety::Reason::kDriveRebooted});
  }
  for (const auto& e : checked) {
    if (auto ok = verify(i, e.index, e.sub_index, e.expected); !ok) {
      return ok;
    }
    if (!audit_.add(e)) {
      return fail("the parameter audit table is full");
    }
  }
  auto resolution = sdo_transfer(i, false, 0x2000, 0, 0, 4);
  if (!resolution) {
    return std::unexpected(resolution.error());
  }
  if (*resolution == 0) {
    return fail("drive node " + std::to_string(i + 1) + " reports an encoder resolution of 0");
  }
  resolution_deg_[k] = static_cast<double>(*resolution) / kMicroDegPerDeg;
  boots_at_bring_up_[k] = proxies_[k].boot_count();
  seen_operational_[k] = false;
  spdlog::info(
      "drive {}: configured and read back (heartbeat {} ms, consumer {} ms, 0x6007={}, "
      "0x605A={}, {} objects audited), encoder {} udeg/count, serial {}",
      i + 1, params_.heartbeat_producer_ms, params_.master_heartbeat_consumer_ms,
      static_cast<int>(params_.abort_connection_option),
      static_cast<int>(params_.quick_stop_option), checked.size(), *resolution, identity[3]);
  return {};
}

}  // namespace mrac::gateway
