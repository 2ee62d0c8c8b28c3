#include "mrac/drive/pdo.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "byte_order.hpp"

namespace mrac::drive {
namespace {

CanFrame make_frame(std::uint32_t id, std::uint8_t dlc) {
  CanFrame frame;
  frame.id = id;
  frame.dlc = dlc;
  return frame;
}

DecodeStatus check_frame(const CanFrame& frame, std::uint32_t expected_id, std::uint8_t dlc) {
  if (!is_classic_data(frame)) {
    return DecodeStatus::kNotClassic;
  }
  if (frame.id != expected_id) {
    return DecodeStatus::kWrongId;
  }
  return frame.dlc == dlc ? DecodeStatus::kOk : DecodeStatus::kWrongDlc;
}

std::int16_t clamp_mv(std::int16_t voltage_mv) {
  return std::clamp(voltage_mv, static_cast<std::int16_t>(-kMaxVoltage_mV), kMaxVoltage_mV);
}

template <class Int>
Int saturate(double value) {
  if (std::isnan(value)) {
    return 0;
  }
  const double rounded = std::round(value);
  if (rounded >= static_cast<double>(std::numeric_limits<Int>::max())) {
    return std::numeric_limits<Int>::max();
  }
  if (rounded <= static_cast<double>(std::numeric_limits<Int>::min())) {
    return std::numeric_limits<Int>::min();
  }
  return static_cast<Int>(rounded);
}

}  // namespace

std::int16_t voltage_to_mv(double voltage_v) noexcept {
  return clamp_mv(saturate<std::int16_t>(voltage_v * 1000.0));
}

std::int16_t clamp_voltage_mv(std::int16_t voltage_mv, bool& clamped) noexcept {
  const std::int16_t result = clamp_mv(voltage_mv);
  clamped = result != voltage_mv;
  return result;
}

std::int16_t saturate_i16(double value) noexcept { return saturate<std::int16_t>(value); }

std::int32_t saturate_i32(double value) noexcept { return saturate<std::int32_t>(value); }

std::int16_t pack_velocity(std::int32_t velocity_counts_s) noexcept {
  const double lsb = static_cast<double>(velocity_counts_s) / kPackedVelocityLsb_counts_s;
  return std::clamp(saturate<std::int16_t>(lsb), static_cast<std::int16_t>(-32767),
                    static_cast<std::int16_t>(32767));
}

std::int32_t unpack_velocity(std::int16_t packed) noexcept {
  return static_cast<std::int32_t>(packed) * kPackedVelocityLsb_counts_s;
}

CanFrame encode_rpdo1(std::uint8_t node_id, const Rpdo1& rpdo) noexcept {
  CanFrame frame = make_frame(kRpdo1Base + (node_id & 0x7FU), 4);
  detail::put_u16(frame.data, 0, rpdo.controlword);
  detail::put_i16(frame.data, 2, clamp_mv(rpdo.target_voltage_mv));
  return frame;
}

DecodeStatus decode_rpdo1(const CanFrame& frame, std::uint8_t node_id, Rpdo1& out) noexcept {
  const DecodeStatus status = check_frame(frame, kRpdo1Base + node_id, 4);
  if (status == DecodeStatus::kOk) {
    out.controlword = detail::get_u16(frame.data, 0);
    out.target_voltage_mv = detail::get_i16(frame.data, 2);
  }
  return status;
}

CanFrame encode_tpdo1(std::uint8_t node_id, const Tpdo1& tpdo) noexcept {
  CanFrame frame = make_frame(kTpdo1Base + (node_id & 0x7FU), 8);
  detail::put_u16(frame.data, 0, tpdo.statusword);
  detail::put_i32(frame.data, 2, tpdo.position_counts);
  detail::put_i16(frame.data, 6, tpdo.voltage_mv);
  return frame;
}

DecodeStatus decode_tpdo1(const CanFrame& frame, std::uint8_t node_id, Tpdo1& out) noexcept {
  const DecodeStatus status = check_frame(frame, kTpdo1Base + node_id, 8);
  if (status == DecodeStatus::kOk) {
    out.statusword = detail::get_u16(frame.data, 0);
    out.position_counts = detail::get_i32(frame.data, 2);
    out.voltage_mv = detail::get_i16(frame.data, 6);
  }
  return status;
}

CanFrame encode_tpdo2(std::uint8_t node_id, const Tpdo2& tpdo) noexcept {
  CanFrame frame = make_frame(kTpdo2Base + (node_id & 0x7FU), 6);
  detail::put_i32(frame.data, 0, tpdo.velocity_counts_s);
  detail::put_i16(frame.data, 4, tpdo.current_ma);
  return frame;
}

DecodeStatus decode_tpdo2(const CanFrame& frame, std::uint8_t node_id, Tpdo2& out) noexcept {
  const DecodeStatus status = check_frame(frame, kTpdo2Base + node_id, 6);
  if (status == DecodeStatus::kOk) {
    out.velocity_counts_s = detail::get_i32(frame.data, 0);
    out.current_ma = detail::get_i16(frame.data, 4);
  }
  return status;
}

CanFrame encode_packed_rpdo(
    const std::array<std::int16_t, kPackedDriveCount>& voltages_mv) noexcept {
  CanFrame frame = make_frame(kPackedRpdoCobId, 2 * kPackedDriveCount);
  for (std::size_t i = 0; i < voltages_mv.size(); ++i) {
    detail::put_i16(frame.data, 2 * i, clamp_mv(voltages_mv[i]));
  }
  return frame;
}

DecodeStatus decode_packed_rpdo(const CanFrame& frame, std::uint8_t node_id,
                                std::int16_t& voltage_mv) noexcept {
  if (node_id < 1 || node_id > kPackedDriveCount) {
    return DecodeStatus::kWrongId;
  }
  const DecodeStatus status = check_frame(frame, kPackedRpdoCobId, 2 * kPackedDriveCount);
  if (status == DecodeStatus::kOk) {
    voltage_mv = detail::get_i16(frame.data, 2 * static_cast<std::size_t>(node_id - 1));
  }
  return status;
}

CanFrame encode_controlword_rpdo(std::uint8_t node_id, std::uint16_t controlword) noexcept {
  CanFrame frame = make_frame(kRpdo1Base + (node_id & 0x7FU), 2);
  detail::put_u16(frame.data, 0, controlword);
  return frame;
}

DecodeStatus decode_controlword_rpdo(const CanFrame& frame, std::uint8_t node_id,
                                     std::uint16_t& controlword) noexcept {
  const DecodeStatus status = check_frame(frame, kRpdo1Base + node_id, 2);
  if (status == DecodeStatus::kOk) {
    controlword = detail::get_u16(frame.data, 0);
  }
  return status;
}

CanFrame encode_packed_tpdo(std::uint8_t node_id, const PackedTpdo& tpdo) noexcept {
  CanFrame frame = make_frame(kTpdo1Base + (node_id & 0x7FU), 8);
  detail::put_u16(frame.data, 0, tpdo.statusword);
  detail::put_i32(frame.data, 2, tpdo.position_counts);
  detail::put_i16(frame.data, 6, pack_velocity(tpdo.velocity_counts_s));
  return frame;
}

DecodeStatus decode_packed_tpdo(const CanFrame& frame, std::uint8_t node_id,
                                PackedTpdo& out) noexcept {
  const DecodeStatus status = check_frame(frame, kTpdo1Base + node_id, 8);
  if (status == DecodeStatus::kOk) {
    out.statusword = detail::get_u16(frame.data, 0);
    out.position_counts = detail::get_i32(frame.data, 2);
    out.velocity_counts_s = unpack_velocity(detail::get_i16(frame.data, 6));
  }
  return status;
}

std::span<const PdoMappingObject> pdo_mapping_objects(Mapping mapping) noexcept {
  static constexpr std::array<PdoMappingObject, 3> kDefault = {{
      {0x1600, 2, {0x60400010, 0x20100010}},
      {0x1A00, 3, {0x60410010, 0x60640020, 0x20110010}},
      {0x1A01, 2, {0x606C0020, 0x60780010}},
  }};
  static constexpr std::array<PdoMappingObject, 2> kPacked = {{
      {0x1600, 1, {0x60400010}},
      {0x1A00, 3, {0x60410010, 0x60640020, 0x20120010}},
  }};
  if (mapping == Mapping::kPacked) {
    return kPacked;
  }
  return kDefault;
}

}  // namespace mrac::drive
