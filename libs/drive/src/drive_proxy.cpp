#include "mrac/drive/drive_proxy.hpp"

#include <algorithm>

namespace mrac::drive {
namespace {

using S = DriveState;

constexpr std::uint16_t kShutdownWord = 0x0006;
constexpr std::uint16_t kSwitchOnWord = 0x0007;
constexpr std::uint16_t kEnableOperationWord = 0x000F;
constexpr std::uint16_t kDisableVoltageWord = 0x0000;
constexpr std::uint16_t kQuickStopWord = 0x0002;
constexpr std::uint16_t kFaultResetWord = 0x0080;

}  // namespace

DriveProxy::DriveProxy(std::uint8_t node_id, Mapping mapping) noexcept
    : node_id_(node_id), mapping_(mapping) {}

RxResult DriveProxy::handle(const CanFrame& frame, std::int64_t now_ns) noexcept {
  if (!is_classic_data(frame)) {
    return rx_.count(RxResult::kIgnored);  // not ours to judge: the bus layer counts those
  }
  RxResult result = RxResult::kIgnored;
  if (frame.id == kTpdo1Base + node_id_) {
    result = handle_tpdo1(frame);
  } else if (frame.id == kTpdo2Base + node_id_ && mapping_ == Mapping::kDefault) {
    result = handle_tpdo2(frame);
  } else if (frame.id == kHeartbeatBase + node_id_) {
    result = handle_heartbeat(frame, now_ns);
  } else if (frame.id == kEmcyBase + node_id_) {
    result = handle_emcy(frame);
  }
  return rx_.count(result);
}

RxResult DriveProxy::handle_tpdo1(const CanFrame& frame) noexcept {
  std::uint16_t statusword = 0;
  if (mapping_ == Mapping::kDefault) {
    Tpdo1 tpdo;
    if (const DecodeStatus status = decode_tpdo1(frame, node_id_, tpdo);
        status != DecodeStatus::kOk) {
      return rx_result(status);
    }
    statusword = tpdo.statusword;
    if (!state_from_statusword(statusword)) {
      return RxResult::kBadContent;
    }
    feedback_.position_counts = tpdo.position_counts;
    feedback_.voltage_mv = tpdo.voltage_mv;
  } else {
    PackedTpdo tpdo;
    if (const DecodeStatus status = decode_packed_tpdo(frame, node_id_, tpdo);
        status != DecodeStatus::kOk) {
      return rx_result(status);
    }
    statusword = tpdo.statusword;
    if (!state_from_statusword(statusword)) {
      return RxResult::kBadContent;
    }
    feedback_.position_counts = tpdo.position_counts;
    feedback_.velocity_counts_s = tpdo.velocity_counts_s;
  }
  feedback_.statusword = statusword;
  state_ = state_from_statusword(statusword);
  mark_received(0);
  return RxResult::kAccepted;
}

RxResult DriveProxy::handle_tpdo2(const CanFrame& frame) noexcept {
  Tpdo2 tpdo;
  if (const DecodeStatus status = decode_tpdo2(frame, node_id_, tpdo);
      status != DecodeStatus::kOk) {
    return rx_result(status);
  }
  feedback_.velocity_counts_s = tpdo.velocity_counts_s;
  feedback_.current_ma = tpdo.current_ma;
  mark_received(1);
  return RxResult::kAccepted;
}

RxResult DriveProxy::handle_heartbeat(const CanFrame& frame, std::int64_t now_ns) noexcept {
  Heartbeat heartbeat;
  if (const DecodeStatus status = decode_heartbeat(frame, heartbeat); status != DecodeStatus::kOk) {
    return rx_result(status);
  }
  if (heartbeat.state == NmtState::kBootUp) {
    ++boot_count_;
    state_.reset();  // the drive restarted: its CiA 402 state is unknown until the next TPDO
  }
  nmt_state_ = heartbeat.state;
  last_heartbeat_ns_ = now_ns;
  return RxResult::kAccepted;
}

RxResult DriveProxy::handle_emcy(const CanFrame& frame) noexcept {
  Emcy emcy;
  if (const DecodeStatus status = decode_emcy(frame, emcy); status != DecodeStatus::kOk) {
    return rx_result(status);
  }
  last_emcy_ = emcy;
  ++emcy_count_;
  return RxResult::kAccepted;
}

void DriveProxy::mark_received(std::size_t tpdo) noexcept {
  if (received_[tpdo]) {
    ++gaps_[tpdo].duplicates;
  }
  received_[tpdo] = true;
}

void DriveProxy::close_cycle() noexcept {
  const std::size_t mapped = mapping_ == Mapping::kDefault ? 2 : 1;
  for (std::size_t i = 0; i < mapped; ++i) {
    if (received_[i]) {
      gaps_[i].consecutive = 0;
    } else {
      ++gaps_[i].consecutive;
      ++gaps_[i].missed;
    }
    received_[i] = false;
  }
}

std::uint32_t DriveProxy::gap_cycles() const noexcept {
  return mapping_ == Mapping::kDefault ? std::max(gaps_[0].consecutive, gaps_[1].consecutive)
                                       : gaps_[0].consecutive;
}

std::optional<std::int64_t> DriveProxy::heartbeat_age_ns(std::int64_t now_ns) const noexcept {
  if (!nmt_state_) {
    return std::nullopt;
  }
  return now_ns - last_heartbeat_ns_;
}

std::uint16_t DriveProxy::controlword_towards(DriveRequest request) const noexcept {
  if (!state_) {
    return kDisableVoltageWord;
  }
  const S state = *state_;
  switch (request) {
    case DriveRequest::kDisableVoltage:
      return kDisableVoltageWord;
    case DriveRequest::kQuickStop:
      return kQuickStopWord;
    case DriveRequest::kFaultReset:
      if (state == S::kFault) {
        return (last_controlword_ & controlword::kFaultReset) != 0 ? kDisableVoltageWord
                                                                   : kFaultResetWord;
      }
      return kDisableVoltageWord;
    case DriveRequest::kEnableOperation:
    case DriveRequest::kDisableOperation:
    case DriveRequest::kShutdown:
      break;
  }
  // Up the ladder one transition per cycle: 2 (shutdown), 3 (switch on), 4 (enable operation).
  switch (state) {
    case S::kSwitchOnDisabled:
      return kShutdownWord;
    case S::kReadyToSwitchOn:
      return request == DriveRequest::kShutdown ? kShutdownWord : kSwitchOnWord;
    case S::kSwitchedOn:
    case S::kOperationEnabled:
      if (request == DriveRequest::kEnableOperation) {
        return kEnableOperationWord;
      }
      return request == DriveRequest::kShutdown ? kShutdownWord : kSwitchOnWord;
    case S::kQuickStopActive:  // 12: back to Switch on disabled, then up again
    case S::kNotReadyToSwitchOn:
    case S::kFaultReactionActive:
    case S::kFault:  // only an explicit kFaultReset leaves Fault
      break;
  }
  return kDisableVoltageWord;
}

std::uint16_t DriveProxy::next_controlword(DriveRequest request) noexcept {
  const std::uint16_t word = controlword_towards(request);
  controlword_changed_ = word != last_controlword_;
  last_controlword_ = word;
  return word;
}

bool DriveProxy::reached(DriveRequest request) const noexcept {
  if (!state_) {
    return false;
  }
  switch (request) {
    case DriveRequest::kEnableOperation:
      return *state_ == S::kOperationEnabled;
    case DriveRequest::kDisableOperation:
      return *state_ == S::kSwitchedOn;
    case DriveRequest::kShutdown:
      return *state_ == S::kReadyToSwitchOn;
    case DriveRequest::kDisableVoltage:
      return *state_ == S::kSwitchOnDisabled;
    case DriveRequest::kQuickStop:
      return *state_ == S::kQuickStopActive || *state_ == S::kSwitchOnDisabled;
    case DriveRequest::kFaultReset:
      return *state_ != S::kFault && *state_ != S::kFaultReactionActive;
  }
  return false;
}

}  // namespace mrac::drive
