#include "mrac/rt/wake_signal.hpp"

#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <ctime>

namespace mrac::rt {
namespace {

long futex(std::atomic<std::uint32_t>* address, int op, std::uint32_t value,
           const timespec* timeout) {
  static_assert(sizeof(std::atomic<std::uint32_t>) == sizeof(std::uint32_t));
  return syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(address), op, value, timeout,
                 nullptr, 0);
}

}  // namespace

void WakeSignal::notify() noexcept {
  count_.fetch_add(1, std::memory_order_release);
  futex(&count_, FUTEX_WAKE_PRIVATE, 1, nullptr);
}

bool WakeSignal::wait_for(std::uint32_t seen, std::int64_t timeout_ns) noexcept {
  if (count_.load(std::memory_order_acquire) != seen) {
    return true;
  }
  if (timeout_ns <= 0) {
    return false;
  }
  timespec timeout{};
  timeout.tv_sec = static_cast<time_t>(timeout_ns / 1'000'000'000);
  timeout.tv_nsec = static_cast<long>(timeout_ns % 1'000'000'000);
  futex(&count_, FUTEX_WAIT_PRIVATE, seen, &timeout);
  return count_.load(std::memory_order_acquire) != seen;
}

}  // namespace mrac::rt
