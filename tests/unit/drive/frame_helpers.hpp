#pragma once
// Frames written out byte by byte, as the CiA bit definitions give them.
#include <cstdint>
#include <initializer_list>

#include "mrac/can/can_frame.hpp"

namespace mrac::drive::test {

inline can::CanFrame frame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
  can::CanFrame f;
  f.id = id;
  f.dlc = static_cast<std::uint8_t>(bytes.size());
  std::size_t i = 0;
  for (std::uint8_t b : bytes) {
    f.data[i++] = b;
  }
  return f;
}

inline bool same_frame(const can::CanFrame& a, const can::CanFrame& b) {
  return a.id == b.id && a.dlc == b.dlc && a.data == b.data && a.extended == b.extended &&
         a.rtr == b.rtr && a.error == b.error;
}

}  // namespace mrac::drive::test
