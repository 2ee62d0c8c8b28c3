#pragma once
/// A counter one thread bumps and another waits on with a timeout (Linux futex). Lets a loop
/// thread sleep until a DDS listener has delivered what it waits for, without a lock.
#include <atomic>
#include <cstdint>

namespace mrac::rt {

class WakeSignal {
 public:
  /// Real-time: no allocation or locks (one futex syscall).
  void notify() noexcept;
  /// The current count, to pass to wait_for().
  std::uint32_t count() const noexcept { return count_.load(std::memory_order_acquire); }
  /// Sleeps until the count differs from `seen` or `timeout_ns` passes. False on timeout.
  /// Real-time: no allocation or locks.
  bool wait_for(std::uint32_t seen, std::int64_t timeout_ns) noexcept;

 private:
  std::atomic<std::uint32_t> count_{0};
};

}  // namespace mrac::rt
