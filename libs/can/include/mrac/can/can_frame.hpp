#pragma once
/// A classic CAN frame (CAN 2.0A/B): 11- or 29-bit identifier, RTR, DLC 0-8, error flag.
#include <array>
#include <cstdint>

namespace mrac::can {

inline constexpr std::uint32_t kMaxStandardId = 0x7FF;
inline constexpr std::uint32_t kMaxExtendedId = 0x1FFFFFFF;
inline constexpr std::uint8_t kMaxDlc = 8;

struct CanFrame {
  std::uint32_t id = 0;  ///< 11-bit, or 29-bit when `extended`
  std::uint8_t dlc = 0;  ///< data length code, 0-8
  std::array<std::uint8_t, 8> data{};
  bool extended = false;
  bool rtr = false;
  bool error = false;  ///< an error frame reported by the controller (SocketCAN)
};

/// True when the id fits its format and the DLC is at most 8.
constexpr bool is_valid(const CanFrame& frame) {
  return frame.dlc <= kMaxDlc && frame.id <= (frame.extended ? kMaxExtendedId : kMaxStandardId);
}

}  // namespace mrac::can
