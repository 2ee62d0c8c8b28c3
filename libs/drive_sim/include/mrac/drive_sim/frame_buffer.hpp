#pragma once
/// A fixed-capacity outbox of CAN frames: no allocation, overflow is counted.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "mrac/can/can_frame.hpp"

namespace mrac::drive {

template <std::size_t Capacity>
class FrameBuffer {
 public:
  /// False (and counted) when full.
  bool push(const can::CanFrame& frame) noexcept {
    if (size_ == Capacity) {
      ++dropped_;
      return false;
    }
    frames_[size_++] = frame;
    return true;
  }
  std::span<const can::CanFrame> frames() const noexcept { return {frames_.data(), size_}; }
  void clear() noexcept { size_ = 0; }
  std::size_t size() const noexcept { return size_; }
  bool empty() const noexcept { return size_ == 0; }
  std::uint64_t dropped() const noexcept { return dropped_; }

 private:
  std::array<can::CanFrame, Capacity> frames_{};
  std::size_t size_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace mrac::drive
