#include "mrac/drive_sim/simulated_drive.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace mrac::drive {
namespace {

constexpr std::int64_t kNsPerMs = 1'000'000;
constexpr double kSPerNs = 1e-9;

bool ramps_then_disables(QuickStopOption option) {
  return option == QuickStopOption::kDisableDrive || option == QuickStopOption::kSlowDownRamp ||
         option == QuickStopOption::kQuickStopRamp;
}

}  // namespace

Result<SimulatedDrive> SimulatedDrive::create(const SimulatedDriveConfig& config) {
  const std::string who = "drive node " + std::to_string(config.node_id);
  if (!is_node_id(config.node_id)) {
    return fail(who + ": node id must be in [1, 127]");
  }
  if (config.mapping == Mapping::kPacked && config.node_id > kPackedDriveCount) {
    return fail(who + ": the packed mapping carries nodes 1-4 only");
  }
  if (config.position_min_counts > config.position_max_counts) {
    return fail(who + ": position_min_counts is above position_max_counts");
  }
  if (!std::isfinite(config.current_limit_a) || config.current_limit_a <= 0.0) {
    return fail(who + ": current_limit_a must be positive");
  }
  if (config.encoder_resolution_udeg_per_count == 0) {
    return fail(who + ": encoder resolution must be positive");
  }
  const DriveParams& p = config.params;
  if (!(p.quick_stop_ramp_v_per_s > 0.0) || !(p.slow_down_ramp_v_per_s > 0.0) ||
      !std::isfinite(p.quick_stop_ramp_v_per_s) || !std::isfinite(p.slow_down_ramp_v_per_s)) {
    return fail(who + ": the quick-stop and slow-down ramps must be positive");
  }
  return SimulatedDrive(config);
}

SimulatedDrive::SimulatedDrive(const SimulatedDriveConfig& config) noexcept : config_(config) {
  reset_application();
  reset_communication();
}

void SimulatedDrive::reset_communication() noexcept {
  heartbeat_producer_ms_ = config_.params.heartbeat_producer_ms;
  consumer_heartbeat_ = 0;
  monitoring_ = false;
}

void SimulatedDrive::reset_application() noexcept {
  abort_connection_option_ = config_.params.abort_connection_option;
  quick_stop_option_ = config_.params.quick_stop_option;
  state_ = DriveState::kNotReadyToSwitchOn;
  last_controlword_ = 0;
  target_voltage_mv_ = 0;
  voltage_limited_ = false;
  applied_voltage_v_ = 0.0;
  error_register_ = 0;
  position_inside_ = true;
  at_current_limit_since_ns_ = -1;
}

void SimulatedDrive::boot(std::int64_t now_ns) noexcept {
  send(encode_heartbeat(config_.node_id, NmtState::kBootUp));
  nmt_state_ = NmtState::kPreOperational;
  next_heartbeat_ns_ = now_ns + heartbeat_producer_ms_ * kNsPerMs;
  if (state_ == DriveState::kNotReadyToSwitchOn) {
    state_ = DriveState::kSwitchOnDisabled;  // transition 1: self-test passed
  }
}

RxResult SimulatedDrive::handle(const CanFrame& frame, std::int64_t now_ns) noexcept {
  if (!is_classic_data(frame)) {
    return rx_.count(RxResult::kNotClassic);
  }
  if (nmt_state_ == NmtState::kBootUp) {
    return rx_.count(RxResult::kIgnored);  // still initialising
  }
  const std::uint8_t node = config_.node_id;
  RxResult result = RxResult::kIgnored;
  if (frame.id == kNmtCobId) {
    result = handle_nmt(frame, now_ns);
  } else if (frame.id == kSdoRequestBase + node) {
    result = handle_sdo(frame, now_ns);
  } else if (frame.id == kRpdo1Base + node ||
             (config_.mapping == Mapping::kPacked && frame.id == kPackedRpdoCobId)) {
    result = handle_rpdo(frame, now_ns);
  } else if (frame.id > kHeartbeatBase && frame.id <= kHeartbeatBase + kMaxNodeId) {
    result = handle_heartbeat(frame, now_ns);
  }
  return rx_.count(result);
}

RxResult SimulatedDrive::handle_nmt(const CanFrame& frame, std::int64_t now_ns) noexcept {
  NmtMessage message;
  const DecodeStatus status = decode_nmt(frame, message);
  if (status != DecodeStatus::kOk) {
    return rx_result(status);
  }
  if (message.node_id != 0 && message.node_id != config_.node_id) {
    return RxResult::kIgnored;
  }
  switch (message.command) {
    case NmtCommand::kStart:
      nmt_state_ = NmtState::kOperational;
      break;
    case NmtCommand::kStop:
      nmt_state_ = NmtState::kStopped;
      connection_lost(emcy::kCommunication, now_ns);
      break;
    case NmtCommand::kEnterPreOperational:
      nmt_state_ = NmtState::kPreOperational;
      break;
    case NmtCommand::kResetNode:
      reset_application();
      reset_communication();
      boot(now_ns);
      break;
    case NmtCommand::kResetCommunication:
      connection_lost(emcy::kCommunication, now_ns);
      reset_communication();
      boot(now_ns);
      break;
  }
  return RxResult::kAccepted;
}

RxResult SimulatedDrive::handle_sdo(const CanFrame& frame, std::int64_t now_ns) noexcept {
  SdoRequest request;
  const DecodeStatus status = decode_sdo_request(frame, config_.node_id, request);
  if (nmt_state_ == NmtState::kStopped) {
    // SDO is not available in Stopped: no answer, but a malformed request is still counted.
    return status == DecodeStatus::kOk ? RxResult::kIgnored : rx_result(status);
  }
  if (status == DecodeStatus::kBadContent) {
    send(encode_sdo_abort(config_.node_id, request.index, request.sub_index,
                          SdoAbortCode::kCommandSpecifier));
  }
  if (status != DecodeStatus::kOk) {
    return rx_result(status);
  }
  SdoResponse response;
  response.index = request.index;
  response.sub_index = request.sub_index;
  SdoAbortCode abort = SdoAbortCode::kNone;
  switch (request.type) {
    case SdoRequestType::kUpload:
      response.type = SdoResponseType::kUploadData;
      abort = read_object(request.index, request.sub_index, response.value, response.size_bytes);
      break;
    case SdoRequestType::kDownload:
      response.type = SdoResponseType::kDownloadAck;
      abort =
          write_object(request.index, request.sub_index, request.value, request.size_bytes, now_ns);
      break;
    case SdoRequestType::kAbort:
      return RxResult::kAccepted;  // expedited transfers leave nothing to abort
  }
  if (abort != SdoAbortCode::kNone) {
    response.type = SdoResponseType::kAbort;
    response.abort_code = abort;
  }
  send(encode_sdo_response(config_.node_id, response));
  return RxResult::kAccepted;
}

RxResult SimulatedDrive::malformed_rpdo(DecodeStatus status) noexcept {
  if (status == DecodeStatus::kWrongDlc && nmt_state_ == NmtState::kOperational) {
    raise_fault(emcy::kPdoLength, error_register::kCommunication);
  }
  return rx_result(status);
}

RxResult SimulatedDrive::handle_rpdo(const CanFrame& frame, std::int64_t now_ns) noexcept {
  const std::uint8_t node = config_.node_id;
  DecodeStatus status = DecodeStatus::kWrongId;
  std::uint16_t controlword = 0;
  std::int16_t voltage_mv = 0;
  bool has_controlword = false;
  bool has_voltage = false;
  if (config_.mapping == Mapping::kDefault) {
    Rpdo1 rpdo;
    status = decode_rpdo1(frame, node, rpdo);
    controlword = rpdo.controlword;
    voltage_mv = rpdo.target_voltage_mv;
    has_controlword = has_voltage = true;
  } else if (frame.id == kPackedRpdoCobId) {
    status = decode_packed_rpdo(frame, node, voltage_mv);
    has_voltage = true;
  } else {
    status = decode_controlword_rpdo(frame, node, controlword);
    has_controlword = true;
  }
  if (status != DecodeStatus::kOk) {
    return malformed_rpdo(status);
  }
  if (nmt_state_ != NmtState::kOperational) {
    return RxResult::kIgnored;  // PDOs only in Operational
  }
  if (has_controlword) {
    apply_controlword(controlword, now_ns);
  }
  if (has_voltage) {
    apply_voltage(voltage_mv);
  }
  return RxResult::kAccepted;
}

RxResult SimulatedDrive::handle_heartbeat(const CanFrame& frame, std::int64_t now_ns) noexcept {
  const auto monitored_node = static_cast<std::uint8_t>((consumer_heartbeat_ >> 16U) & 0xFFU);
  const auto consumer_ms = static_cast<std::uint16_t>(consumer_heartbeat_ & 0xFFFFU);
  if (consumer_ms == 0 || frame.id != kHeartbeatBase + monitored_node) {
    return RxResult::kIgnored;
  }
  Heartbeat heartbeat;
  const DecodeStatus status = decode_heartbeat(frame, heartbeat);
  if (status != DecodeStatus::kOk) {
    return rx_result(status);
  }
  monitoring_ = true;
  last_consumed_heartbeat_ns_ = now_ns;
  if ((error_register_ & error_register::kCommunication) != 0 && state_ != DriveState::kFault &&
      state_ != DriveState::kFaultReactionActive) {
    error_register_ = 0;  // the master is back
    send_emcy(emcy::kErrorReset);
  }
  return RxResult::kAccepted;
}

void SimulatedDrive::apply_controlword(std::uint16_t controlword, std::int64_t now_ns) noexcept {
  const DriveCommand command = decode_controlword(controlword, last_controlword_, state_);
  last_controlword_ = controlword;
  apply_command(command, now_ns);
}

void SimulatedDrive::apply_voltage(std::int16_t voltage_mv) noexcept {
  target_voltage_mv_ = clamp_voltage_mv(voltage_mv, voltage_limited_);
  if (state_ == DriveState::kOperationEnabled) {
    applied_voltage_v_ = target_voltage_mv_ / 1000.0;
  }
}

void SimulatedDrive::apply_command(DriveCommand command, std::int64_t now_ns) noexcept {
  const bool can_resume = !ramps_then_disables(quick_stop_option_);
  if (const auto next = next_state(state_, command, can_resume)) {
    enter_state(*next, now_ns);
  }
}

void SimulatedDrive::enter_state(DriveState state, std::int64_t now_ns) noexcept {
  const DriveState previous = state_;
  state_ = state;
  switch (state) {
    case DriveState::kOperationEnabled:
      applied_voltage_v_ = target_voltage_mv_ / 1000.0;
      break;
    case DriveState::kQuickStopActive:
      quick_stop_start_ns_ = now_ns;
      quick_stop_start_v_ = applied_voltage_v_;
      run_quick_stop_ramp(now_ns);
      break;
    case DriveState::kSwitchOnDisabled:
      applied_voltage_v_ = 0.0;
      if (previous == DriveState::kFault) {
        error_register_ = 0;
        at_current_limit_since_ns_ = -1;
        send_emcy(emcy::kErrorReset);
      }
      break;
    default:
      applied_voltage_v_ = 0.0;
      break;
  }
}

void SimulatedDrive::run_quick_stop_ramp(std::int64_t now_ns) noexcept {
  double rate_v_per_s = config_.params.quick_stop_ramp_v_per_s;
  if (quick_stop_option_ == QuickStopOption::kSlowDownRamp ||
      quick_stop_option_ == QuickStopOption::kSlowDownRampStay) {
    rate_v_per_s = config_.params.slow_down_ramp_v_per_s;
  }
  double magnitude_v = 0.0;
  if (quick_stop_option_ != QuickStopOption::kDisableDrive) {
    const double elapsed_s = static_cast<double>(now_ns - quick_stop_start_ns_) * kSPerNs;
    magnitude_v = std::abs(quick_stop_start_v_) - rate_v_per_s * elapsed_s;
  }
  applied_voltage_v_ = magnitude_v > 0.0 ? std::copysign(magnitude_v, quick_stop_start_v_) : 0.0;
  if (applied_voltage_v_ == 0.0 && ramps_then_disables(quick_stop_option_)) {
    enter_state(DriveState::kSwitchOnDisabled, now_ns);  // transition 12, automatic
  }
}

void SimulatedDrive::connection_lost(std::uint16_t emcy_code, std::int64_t now_ns) noexcept {
  switch (abort_connection_option_) {
    case AbortConnectionOption::kNoAction:
      break;
    case AbortConnectionOption::kFault:
      raise_fault(emcy_code, error_register::kCommunication);
      break;
    case AbortConnectionOption::kDisableVoltage:
      apply_command(DriveCommand::kDisableVoltage, now_ns);
      break;
    case AbortConnectionOption::kQuickStop:
      apply_command(DriveCommand::kQuickStop, now_ns);
      break;
  }
}

void SimulatedDrive::raise_fault(std::uint16_t emcy_code, std::uint8_t error_bits) noexcept {
  if (state_ == DriveState::kFault || state_ == DriveState::kFaultReactionActive) {
    return;
  }
  error_register_ |= static_cast<std::uint8_t>(error_bits | error_register::kGeneric);
  send_emcy(emcy_code);
  state_ = DriveState::kFaultReactionActive;  // transition 13; tick() completes 14
  applied_voltage_v_ = 0.0;
  at_current_limit_since_ns_ = -1;
}

void SimulatedDrive::send_emcy(std::uint16_t code) noexcept {
  last_emcy_code_ = code;
  if (nmt_state_ == NmtState::kPreOperational || nmt_state_ == NmtState::kOperational) {
    send(encode_emcy(Emcy{config_.node_id, code, error_register_, {}}));
  }
}

void SimulatedDrive::tick(std::int64_t now_ns) noexcept {
  if (nmt_state_ == NmtState::kBootUp) {
    boot(now_ns);
  }
  if (heartbeat_producer_ms_ != 0 && now_ns >= next_heartbeat_ns_) {
    send(encode_heartbeat(config_.node_id, nmt_state_));
    const std::int64_t period_ns = heartbeat_producer_ms_ * kNsPerMs;
    next_heartbeat_ns_ += period_ns;
    if (next_heartbeat_ns_ <= now_ns) {
      next_heartbeat_ns_ = now_ns + period_ns;  // fell behind: do not burst
    }
  }
  const std::int64_t consumer_ns = (consumer_heartbeat_ & 0xFFFFU) * kNsPerMs;
  if (monitoring_ && now_ns - last_consumed_heartbeat_ns_ >= consumer_ns) {
    monitoring_ = false;  // re-armed by the next heartbeat
    if (abort_connection_option_ == AbortConnectionOption::kFault) {
      raise_fault(emcy::kHeartbeatError, error_register::kCommunication);
    } else {
      error_register_ |= error_register::kCommunication | error_register::kGeneric;
      send_emcy(emcy::kHeartbeatError);
      connection_lost(emcy::kHeartbeatError, now_ns);
    }
  }
  if (state_ == DriveState::kFaultReactionActive) {
    state_ = DriveState::kFault;  // transition 14: the reaction (0 V, brake) is immediate
  }
  if (state_ == DriveState::kQuickStopActive) {
    run_quick_stop_ramp(now_ns);
  }
}

std::int64_t SimulatedDrive::next_timer_ns(std::int64_t now_ns) const noexcept {
  if (nmt_state_ == NmtState::kBootUp || state_ == DriveState::kFaultReactionActive ||
      state_ == DriveState::kQuickStopActive) {
    return now_ns;
  }
  std::int64_t next = std::numeric_limits<std::int64_t>::max();
  if (heartbeat_producer_ms_ != 0) {
    next = std::min(next, next_heartbeat_ns_);
  }
  if (monitoring_) {
    next = std::min(next, last_consumed_heartbeat_ns_ +
                              static_cast<std::int64_t>(consumer_heartbeat_ & 0xFFFFU) * kNsPerMs);
  }
  return next;
}

void SimulatedDrive::measure(const MotorSample& measurement, std::int64_t now_ns) noexcept {
  measurement_ = measurement;
  check_position(measurement.position_counts);
  check_current(measurement.current_a, now_ns);
}

void SimulatedDrive::check_position(std::int32_t position_counts) noexcept {
  const bool inside = position_counts >= config_.position_min_counts &&
                      position_counts <= config_.position_max_counts;
  if (!inside && position_inside_) {
    raise_fault(emcy::kPositionLimit, error_register::kDeviceProfile);
  }
  position_inside_ = inside;
}

void SimulatedDrive::check_current(double current_a, std::int64_t now_ns) noexcept {
  const bool powered =
      state_ == DriveState::kOperationEnabled || state_ == DriveState::kQuickStopActive;
  const bool at_limit =
      !(std::abs(current_a) < kAtCurrentLimitFraction * config_.current_limit_a);  // NaN too
  if (!powered || !at_limit) {
    at_current_limit_since_ns_ = -1;
    return;
  }
  if (at_current_limit_since_ns_ < 0) {
    at_current_limit_since_ns_ = now_ns;
  }
  const auto limit_ns = static_cast<std::int64_t>(config_.params.over_current_time_ms) * kNsPerMs;
  if (now_ns - at_current_limit_since_ns_ >= limit_ns) {
    raise_fault(emcy::kContinuousOverCurrent, error_register::kCurrent);
  }
}

void SimulatedDrive::on_sync(const MotorSample& measurement, std::int64_t now_ns) noexcept {
  measure(measurement, now_ns);
  if (nmt_state_ != NmtState::kOperational) {
    return;
  }
  const std::uint8_t node = config_.node_id;
  const std::int32_t velocity = saturate_i32(measurement.velocity_counts_s);
  if (config_.mapping == Mapping::kPacked) {
    send(encode_packed_tpdo(node, PackedTpdo{statusword(), measurement.position_counts, velocity}));
    return;
  }
  send(encode_tpdo1(node, Tpdo1{statusword(), measurement.position_counts,
                                saturate_i16(measurement.voltage_v * 1000.0)}));
  send(encode_tpdo2(node, Tpdo2{velocity, saturate_i16(measurement.current_a * 1000.0)}));
}

bool SimulatedDrive::brake_engaged() const noexcept {
  if (state_ == DriveState::kOperationEnabled) {
    return false;
  }
  return !(state_ == DriveState::kQuickStopActive && applied_voltage_v_ != 0.0);
}

std::uint16_t SimulatedDrive::statusword() const noexcept {
  auto word = static_cast<std::uint16_t>(statusword_for(state_) | statusword::kRemote);
  if (voltage_limited_) {
    word |= statusword::kInternalLimitActive;
  }
  const bool faulted = state_ == DriveState::kFault || state_ == DriveState::kFaultReactionActive;
  if (error_register_ != 0 && !faulted) {
    word |= statusword::kWarning;
  }
  return word;
}

}  // namespace mrac::drive
