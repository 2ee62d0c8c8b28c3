#pragma once
/// A periodic loop clock on absolute CLOCK_MONOTONIC time (clock_nanosleep TIMER_ABSTIME),
/// so that the period never drifts with the loop's own work.
#include <cstdint>

namespace mrac::rt {

class PeriodicClock {
 public:
  /// `period_ns` > 0. The first cycle starts one period after `start_ns` (monotonic).
  PeriodicClock(std::int64_t period_ns, std::int64_t start_ns) noexcept;

  /// Sleeps until the next cycle start. Returns how late the wake-up was (ns, >= 0).
  /// When a whole period or more was missed, the missed starts are skipped and counted.
  /// Real-time: no allocation, locks or I/O.
  std::int64_t wait_next() noexcept;

  std::int64_t period_ns() const noexcept { return period_ns_; }
  /// The scheduled start of the current cycle.
  std::int64_t cycle_start_ns() const noexcept { return next_ns_ - period_ns_; }
  std::uint64_t skipped_cycles() const noexcept { return skipped_; }

 private:
  std::int64_t period_ns_;
  std::int64_t next_ns_;
  std::uint64_t skipped_ = 0;
};

}  // namespace mrac::rt
