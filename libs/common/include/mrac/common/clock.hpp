#pragma once
/// Clocks. Sample stamps are CLOCK_REALTIME ns (comparable across synchronised hosts);
/// loops and timeouts use CLOCK_MONOTONIC ns. Real-time safe.
#include <cstdint>
#include <ctime>

namespace mrac {

inline std::int64_t clock_ns(clockid_t clock) noexcept {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

/// Wall-clock time for sample stamps (`stamp_ns` fields).
inline std::int64_t realtime_ns() noexcept { return clock_ns(CLOCK_REALTIME); }
/// Monotonic time for loops, deadlines and durations.
inline std::int64_t monotonic_ns() noexcept { return clock_ns(CLOCK_MONOTONIC); }

}  // namespace mrac
