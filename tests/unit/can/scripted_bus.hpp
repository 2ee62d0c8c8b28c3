#pragma once
// Test doubles: a bus that hands out scripted frames and records what is sent, on a simulated
// clock that advances only when a receive call waits.
#include <chrono>
#include <cstdint>
#include <deque>
#include <string_view>
#include <vector>

#include "mrac/can/can_bus.hpp"

namespace mrac::can::testing {

/// The simulated CLOCK_MONOTONIC of these tests.
inline std::int64_t g_sim_now_ns = 0;
inline std::int64_t sim_clock_ns() noexcept { return g_sim_now_ns; }

class ScriptedBus final : public CanBus {
 public:
  std::deque<ReceivedFrame> incoming;
  std::vector<CanFrame> sent;
  std::vector<std::size_t> batch_sizes;
  BusStatus send_result = BusStatus::kOk;

  BusStatus send(const CanFrame& frame) noexcept override {
    return send_batch(std::span<const CanFrame>(&frame, 1));
  }
  BusStatus send_batch(std::span<const CanFrame> frames) noexcept override {
    if (send_result == BusStatus::kOk) {
      sent.insert(sent.end(), frames.begin(), frames.end());
      batch_sizes.push_back(frames.size());
    }
    return send_result;
  }
  /// An empty script "waits": the simulated clock moves on by the whole timeout.
  BusStatus receive(ReceivedFrame& out, std::chrono::nanoseconds timeout) noexcept override {
    if (incoming.empty()) {
      g_sim_now_ns += timeout.count();
      return BusStatus::kTimeout;
    }
    out = incoming.front();
    incoming.pop_front();
    return BusStatus::kOk;
  }
  BusStats stats() const noexcept override { return BusStats{.frames_sent = sent.size()}; }
  int poll_fd() const noexcept override { return -1; }
  std::string_view uri() const noexcept override { return "scripted:"; }
};

inline CanFrame make_frame(std::uint32_t id, std::uint8_t dlc, std::uint8_t first_byte = 0) {
  CanFrame frame;
  frame.id = id;
  frame.dlc = dlc;
  for (std::uint8_t i = 0; i < dlc && i < kMaxDlc; ++i) {  // a DLC above 8 makes a bad frame
    frame.data[i] = static_cast<std::uint8_t>(first_byte + i);
  }
  return frame;
}

inline bool same_frame(const CanFrame& a, const CanFrame& b) {
  return a.id == b.id && a.dlc == b.dlc && a.data == b.data && a.extended == b.extended &&
         a.rtr == b.rtr && a.error == b.error;
}

}  // namespace mrac::can::testing
