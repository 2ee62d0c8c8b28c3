#include "mrac/rt/periodic_clock.hpp"

#include <cerrno>
#include <ctime>

#include "mrac/common/clock.hpp"

namespace mrac::rt {

PeriodicClock::PeriodicClock(std::int64_t period_ns, std::int64_t start_ns) noexcept
    : period_ns_(period_ns > 0 ? period_ns : 1), next_ns_(start_ns + period_ns_) {}

std::int64_t PeriodicClock::wait_next() noexcept {
  timespec target{};
  target.tv_sec = static_cast<time_t>(next_ns_ / 1'000'000'000);
  target.tv_nsec = static_cast<long>(next_ns_ % 1'000'000'000);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &target, nullptr) == EINTR) {
  }
  const std::int64_t now = monotonic_ns();
  const std::int64_t late = now > next_ns_ ? now - next_ns_ : 0;
  next_ns_ += period_ns_;
  if (now >= next_ns_) {
    const std::int64_t missed = (now - next_ns_) / period_ns_ + 1;
    skipped_ += static_cast<std::uint64_t>(missed);
    next_ns_ += missed * period_ns_;
  }
  return late;
}

}  // namespace mrac::rt
