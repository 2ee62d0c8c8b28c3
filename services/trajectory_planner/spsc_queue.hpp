#pragma once
/// A bounded single-producer single-consumer queue between two threads (a DDS listener and
/// the cycle thread, or the cycle thread and the logging thread). Storage is inside the object.
#include <array>
#include <atomic>
#include <cstddef>

namespace mrac::planner {

template <class T, std::size_t N>
class SpscQueue {
  static_assert(N > 1);

 public:
  /// Producer side; false (nothing stored) when full. Real-time: no allocation, locks or I/O.
  bool push(const T& item) noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    const std::size_t next = (tail + 1) % N;
    if (next == head_.load(std::memory_order_acquire)) {
      return false;
    }
    items_[tail] = item;
    tail_.store(next, std::memory_order_release);
    return true;
  }

  /// Consumer side; false when empty. Real-time: no allocation, locks or I/O.
  bool pop(T& item) noexcept {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head == tail_.load(std::memory_order_acquire)) {
      return false;
    }
    item = items_[head];
    head_.store((head + 1) % N, std::memory_order_release);
    return true;
  }

 private:
  std::array<T, N> items_{};
  std::atomic<std::size_t> head_{0};
  std::atomic<std::size_t> tail_{0};
};

}  // namespace mrac::planner
