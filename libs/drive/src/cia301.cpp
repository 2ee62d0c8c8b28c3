#include "mrac/drive/cia301.hpp"

#include "byte_order.hpp"

namespace mrac::drive {
namespace {

CanFrame make_frame(std::uint32_t id, std::uint8_t dlc) {
  CanFrame frame;
  frame.id = id;
  frame.dlc = dlc;
  return frame;
}

std::uint8_t node_of(std::uint32_t cob_id) { return static_cast<std::uint8_t>(cob_id & 0x7FU); }

bool is_nmt_command(std::uint8_t value) {
  switch (static_cast<NmtCommand>(value)) {
    case NmtCommand::kStart:
    case NmtCommand::kStop:
    case NmtCommand::kEnterPreOperational:
    case NmtCommand::kResetNode:
    case NmtCommand::kResetCommunication:
      return true;
  }
  return false;
}

bool is_heartbeat_state(std::uint8_t value) {
  switch (static_cast<NmtState>(value)) {
    case NmtState::kBootUp:
    case NmtState::kStopped:
    case NmtState::kOperational:
    case NmtState::kPreOperational:
      return true;
  }
  return false;
}

}  // namespace

CobId classify(std::uint32_t cob_id) noexcept {
  if (cob_id > can::kMaxStandardId) {
    return {};
  }
  const std::uint8_t node = node_of(cob_id);
  const std::uint32_t function = cob_id >> 7U;
  auto with_node = [node](CobType type) { return CobId{type, node}; };
  auto node_only = [node](CobType type) { return node == 0 ? CobId{} : CobId{type, node}; };
  switch (function) {
    case 0x0:
      return cob_id == kNmtCobId ? CobId{CobType::kNmt, 0} : CobId{};
    case 0x1:
      return node == 0 ? CobId{CobType::kSync, 0} : CobId{CobType::kEmcy, node};
    case 0x2:
      return node == 0 ? CobId{CobType::kTime, 0} : CobId{};
    case 0x3:
      return with_node(CobType::kTpdo1);
    case 0x4:
      return with_node(CobType::kRpdo1);
    case 0x5:
      return with_node(CobType::kTpdo2);
    case 0x6:
      return with_node(CobType::kRpdo2);
    case 0x7:
      return with_node(CobType::kTpdo3);
    case 0x8:
      return with_node(CobType::kRpdo3);
    case 0x9:
      return with_node(CobType::kTpdo4);
    case 0xA:
      return with_node(CobType::kRpdo4);
    case 0xB:
      return node_only(CobType::kSdoResponse);
    case 0xC:
      return node_only(CobType::kSdoRequest);
    case 0xE:
      return node_only(CobType::kHeartbeat);
    default:
      return {};
  }
}

CanFrame encode_nmt(NmtCommand command, std::uint8_t node_id) noexcept {
  CanFrame frame = make_frame(kNmtCobId, 2);
  frame.data[0] = static_cast<std::uint8_t>(command);
  frame.data[1] = node_id;
  return frame;
}

DecodeStatus decode_nmt(const CanFrame& frame, NmtMessage& out) noexcept {
  if (!is_classic_data(frame)) {
    return DecodeStatus::kNotClassic;
  }
  if (frame.id != kNmtCobId) {
    return DecodeStatus::kWrongId;
  }
  if (frame.dlc != 2) {
    return DecodeStatus::kWrongDlc;
  }
  if (!is_nmt_command(frame.data[0]) || frame.data[1] > kMaxNodeId) {
    return DecodeStatus::kBadContent;
  }
  out.command = static_cast<NmtCommand>(frame.data[0]);
  out.node_id = frame.data[1];
  return DecodeStatus::kOk;
}

CanFrame encode_sync() noexcept { return make_frame(kSyncCobId, 0); }

DecodeStatus decode_sync(const CanFrame& frame) noexcept {
  if (!is_classic_data(frame)) {
    return DecodeStatus::kNotClassic;
  }
  if (frame.id != kSyncCobId) {
    return DecodeStatus::kWrongId;
  }
  return frame.dlc == 0 ? DecodeStatus::kOk : DecodeStatus::kWrongDlc;
}

CanFrame encode_heartbeat(std::uint8_t node_id, NmtState state) noexcept {
  CanFrame frame = make_frame(kHeartbeatBase + (node_id & 0x7FU), 1);
  frame.data[0] = static_cast<std::uint8_t>(state);
  return frame;
}

DecodeStatus decode_heartbeat(const CanFrame& frame, Heartbeat& out) noexcept {
  if (!is_classic_data(frame)) {
    return DecodeStatus::kNotClassic;
  }
  if (frame.id <= kHeartbeatBase || frame.id > kHeartbeatBase + kMaxNodeId) {
    return DecodeStatus::kWrongId;
  }
  if (frame.dlc != 1) {
    return DecodeStatus::kWrongDlc;
  }
  if (!is_heartbeat_state(frame.data[0])) {
    return DecodeStatus::kBadContent;
  }
  out.node_id = node_of(frame.id);
  out.state = static_cast<NmtState>(frame.data[0]);
  return DecodeStatus::kOk;
}

CanFrame encode_emcy(const Emcy& emcy) noexcept {
  CanFrame frame = make_frame(kEmcyBase + (emcy.node_id & 0x7FU), 8);
  detail::put_u16(frame.data, 0, emcy.error_code);
  frame.data[2] = emcy.error_register;
  for (std::size_t i = 0; i < emcy.vendor.size(); ++i) {
    frame.data[3 + i] = emcy.vendor[i];
  }
  return frame;
}

DecodeStatus decode_emcy(const CanFrame& frame, Emcy& out) noexcept {
  if (!is_classic_data(frame)) {
    return DecodeStatus::kNotClassic;
  }
  if (frame.id <= kEmcyBase || frame.id > kEmcyBase + kMaxNodeId) {
    return DecodeStatus::kWrongId;
  }
  if (frame.dlc != 8) {
    return DecodeStatus::kWrongDlc;
  }
  out.node_id = node_of(frame.id);
  out.error_code = detail::get_u16(frame.data, 0);
  out.error_register = frame.data[2];
  for (std::size_t i = 0; i < out.vendor.size(); ++i) {
    out.vendor[i] = frame.data[3 + i];
  }
  return DecodeStatus::kOk;
}

}  // namespace mrac::drive
