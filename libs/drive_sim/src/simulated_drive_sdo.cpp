// The object dictionary a simulated drive serves over expedited SDO.
#include <array>

#include "mrac/drive_sim/simulated_drive.hpp"

namespace mrac::drive {
namespace {

constexpr std::int64_t kNsPerMs = 1'000'000;

enum class Access : std::uint8_t { kReadOnly, kReadWrite };

struct ObjectInfo {
  std::uint8_t size_bytes = 0;
  Access access = Access::kReadOnly;
};

const PdoMappingObject* mapping_object(Mapping mapping, std::uint16_t index) {
  for (const auto& object : pdo_mapping_objects(mapping)) {
    if (object.index == index) {
      return &object;
    }
  }
  return nullptr;
}

SdoAbortCode find_mapping(Mapping mapping, std::uint16_t index, std::uint8_t sub_index,
                          ObjectInfo& info) {
  const PdoMappingObject* object = mapping_object(mapping, index);
  if (object == nullptr) {
    return SdoAbortCode::kNoObject;
  }
  if (sub_index > object->count) {
    return SdoAbortCode::kNoSubIndex;
  }
  info = {sub_index == 0 ? std::uint8_t{1} : std::uint8_t{4}, Access::kReadOnly};
  return SdoAbortCode::kNone;
}

// The entry at index/sub-index, or an abort code for a missing object or sub-index.
SdoAbortCode find_object(Mapping mapping, std::uint16_t index, std::uint8_t sub_index,
                         ObjectInfo& info) {
  switch (index) {
    case 0x1016:
      if (sub_index == 0) {
        info = {1, Access::kReadOnly};  // highest sub-index
        return SdoAbortCode::kNone;
      }
      if (sub_index == 1) {
        info = {4, Access::kReadWrite};
        return SdoAbortCode::kNone;
      }
      return SdoAbortCode::kNoSubIndex;
    case 0x1018:
      info = {sub_index == 0 ? std::uint8_t{1} : std::uint8_t{4}, Access::kReadOnly};
      return sub_index <= 4 ? SdoAbortCode::kNone : SdoAbortCode::kNoSubIndex;
    case 0x1600:
    case 0x1A00:
    case 0x1A01:
      return find_mapping(mapping, index, sub_index, info);
    case 0x1000:
    case 0x1001:
    case 0x1017:
    case 0x6041:
    case 0x2000:
    case 0x6007:
    case 0x605A:
    case 0x6064:
      break;
    default:
      return SdoAbortCode::kNoObject;
  }
  if (sub_index != 0) {
    return SdoAbortCode::kNoSubIndex;
  }
  switch (index) {
    case 0x1001:
      info = {1, Access::kReadOnly};
      break;
    case 0x1017:
    case 0x6007:
    case 0x605A:
      info = {2, Access::kReadWrite};
      break;
    case 0x6041:
      info = {2, Access::kReadOnly};
      break;
    default:  // 0x1000, 0x2000, 0x6064
      info = {4, Access::kReadOnly};
      break;
  }
  return SdoAbortCode::kNone;
}

}  // namespace

SdoAbortCode SimulatedDrive::read_object(std::uint16_t index, std::uint8_t sub_index,
                                         std::uint32_t& value,
                                         std::uint8_t& size_bytes) const noexcept {
  ObjectInfo info;
  if (const SdoAbortCode abort = find_object(config_.mapping, index, sub_index, info);
      abort != SdoAbortCode::kNone) {
    return abort;
  }
  size_bytes = info.size_bytes;
  switch (index) {
    case 0x1000:
      value = kSimDeviceType;
      break;
    case 0x1001:
      value = error_register_;
      break;
    case 0x1018: {
      const std::uint32_t serial =
          config_.serial_number != 0 ? config_.serial_number : 0x10000U + config_.node_id;
      const std::array<std::uint32_t, 5> identity = {4, kSimVendorId, kSimProductCode,
                                                     config_.revision_number, serial};
      value = identity[sub_index];
      break;
    }
    case 0x1600:
    case 0x1A00:
    case 0x1A01: {
      const PdoMappingObject& object = *mapping_object(config_.mapping, index);
      value = sub_index == 0 ? object.count : object.entries[sub_index - 1U];
      break;
    }
    case 0x1016:
      value = sub_index == 0 ? 1U : consumer_heartbeat_;
      break;
    case 0x1017:
      value = heartbeat_producer_ms_;
      break;
    case 0x2000:
      value = config_.encoder_resolution_udeg_per_count;
      break;
    case 0x6007:
      value = static_cast<std::uint16_t>(abort_connection_option_);
      break;
    case 0x605A:
      value = static_cast<std::uint16_t>(quick_stop_option_);
      break;
    case 0x6041:
      value = statusword();
      break;
    case 0x6064:
      value = static_cast<std::uint32_t>(measurement_.position_counts);
      break;
    default:
      return SdoAbortCode::kNoObject;
  }
  return SdoAbortCode::kNone;
}

SdoAbortCode SimulatedDrive::write_object(std::uint16_t index, std::uint8_t sub_index,
                                          std::uint32_t value, std::uint8_t size_bytes,
                                          std::int64_t now_ns) noexcept {
  ObjectInfo info;
  if (const SdoAbortCode abort = find_object(config_.mapping, index, sub_index, info);
      abort != SdoAbortCode::kNone) {
    return abort;
  }
  if (info.access == Access::kReadOnly) {
    return SdoAbortCode::kReadOnly;
  }
  if (size_bytes != 0 && size_bytes != info.size_bytes) {
    return SdoAbortCode::kLengthMismatch;
  }
  const auto value_i16 = static_cast<std::int16_t>(value & 0xFFFFU);
  switch (index) {
    case 0x1016:
      return write_consumer_heartbeat(value);
    case 0x1017:
      heartbeat_producer_ms_ = static_cast<std::uint16_t>(value & 0xFFFFU);
      next_heartbeat_ns_ = now_ns + heartbeat_producer_ms_ * kNsPerMs;
      return SdoAbortCode::kNone;
    case 0x6007:
      if (const auto option = abort_connection_option_from(value_i16)) {
        abort_connection_option_ = *option;
        return SdoAbortCode::kNone;
      }
      return SdoAbortCode::kValueRange;
    case 0x605A:
      if (const auto option = quick_stop_option_from(value_i16)) {
        quick_stop_option_ = *option;
        return SdoAbortCode::kNone;
      }
      return SdoAbortCode::kValueRange;
    default:
      return SdoAbortCode::kGeneral;
  }
}

SdoAbortCode SimulatedDrive::write_consumer_heartbeat(std::uint32_t value) noexcept {
  const std::uint32_t node = (value >> 16U) & 0xFFU;
  if ((value >> 24U) != 0 || node > kMaxNodeId) {
    return SdoAbortCode::kValueRange;  // reserved bits set, or not a node id
  }
  consumer_heartbeat_ = value;
  monitoring_ = false;  // starts again with the first heartbeat received
  if (node == 0) {
    consumer_heartbeat_ = 0;
  }
  return SdoAbortCode::kNone;
}

}  // namespace mrac::drive
