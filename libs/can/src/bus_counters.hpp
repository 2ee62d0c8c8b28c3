#pragma once
// Internal: the counters behind BusStats, safe to bump from the send and the receive thread and
// to read from any thread.
#include <algorithm>
#include <atomic>
#include <cstdint>

#include "mrac/can/can_bus.hpp"

namespace mrac::can::detail {

class Counter {
 public:
  void add(std::uint64_t n = 1) noexcept { value_.fetch_add(n, std::memory_order_relaxed); }
  /// For cumulative counts reported by the kernel: keeps the largest value seen.
  void raise_to(std::uint64_t total) noexcept {
    std::uint64_t seen = value_.load(std::memory_order_relaxed);
    while (seen < total && !value_.compare_exchange_weak(seen, total, std::memory_order_relaxed)) {
    }
  }
  std::uint64_t get() const noexcept { return value_.load(std::memory_order_relaxed); }

 private:
  std::atomic<std::uint64_t> value_{0};
};

struct BusCounters {
  Counter frames_sent;
  Counter frames_received;
  Counter error_frames;
  Counter datagrams_sent;
  Counter datagrams_received;
  Counter foreign_datagrams;
  Counter malformed_datagrams;
  Counter invalid_frames;
  Counter send_errors;
  Counter receive_errors;
  Counter queue_overflows;

  BusStats snapshot() const noexcept {
    return BusStats{.frames_sent = frames_sent.get(),
                    .frames_received = frames_received.get(),
                    .error_frames = error_frames.get(),
                    .datagrams_sent = datagrams_sent.get(),
                    .datagrams_received = datagrams_received.get(),
                    .foreign_datagrams = foreign_datagrams.get(),
                    .malformed_datagrams = malformed_datagrams.get(),
                    .invalid_frames = invalid_frames.get(),
                    .send_errors = send_errors.get(),
                    .receive_errors = receive_errors.get(),
                    .queue_overflows = queue_overflows.get()};
  }
};

}  // namespace mrac::can::detail
