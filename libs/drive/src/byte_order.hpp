#pragma once
// Little-endian field access in a CAN payload (CANopen is little-endian throughout).
#include <array>
#include <cstddef>
#include <cstdint>

namespace mrac::drive::detail {

using Payload = std::array<std::uint8_t, 8>;

constexpr void put_u16(Payload& data, std::size_t at, std::uint16_t value) {
  data[at] = static_cast<std::uint8_t>(value & 0xFFU);
  data[at + 1] = static_cast<std::uint8_t>(value >> 8U);
}

constexpr void put_u32(Payload& data, std::size_t at, std::uint32_t value) {
  put_u16(data, at, static_cast<std::uint16_t>(value & 0xFFFFU));
  put_u16(data, at + 2, static_cast<std::uint16_t>(value >> 16U));
}

constexpr void put_i16(Payload& data, std::size_t at, std::int16_t value) {
  put_u16(data, at, static_cast<std::uint16_t>(value));
}

constexpr void put_i32(Payload& data, std::size_t at, std::int32_t value) {
  put_u32(data, at, static_cast<std::uint32_t>(value));
}

constexpr std::uint16_t get_u16(const Payload& data, std::size_t at) {
  return static_cast<std::uint16_t>(data[at] | (data[at + 1] << 8U));
}

constexpr std::uint32_t get_u32(const Payload& data, std::size_t at) {
  return static_cast<std::uint32_t>(get_u16(data, at)) |
         (static_cast<std::uint32_t>(get_u16(data, at + 2)) << 16U);
}

constexpr std::int16_t get_i16(const Payload& data, std::size_t at) {
  return static_cast<std::int16_t>(get_u16(data, at));
}

constexpr std::int32_t get_i32(const Payload& data, std::size_t at) {
  return static_cast<std::int32_t>(get_u32(data, at));
}

}  // namespace mrac::drive::detail
