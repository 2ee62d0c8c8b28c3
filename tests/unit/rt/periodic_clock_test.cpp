#include "mrac/rt/periodic_clock.hpp"

#include <gtest/gtest.h>

#include "mrac/common/clock.hpp"

namespace mrac::rt {
namespace {

// Uses the real clock with a short period: asserts the schedule, not the timing quality.
TEST(PeriodicClock, CycleStartsAdvanceByExactlyOnePeriod) {
  const std::int64_t period = 1'000'000;
  PeriodicClock clock(period, monotonic_ns());
  clock.wait_next();
  const std::int64_t first = clock.cycle_start_ns();
  for (int i = 0; i < 5; ++i) {
    clock.wait_next();
  }
  EXPECT_EQ((clock.cycle_start_ns() - first) % period, 0);
  EXPECT_GE(clock.cycle_start_ns() - first, 5 * period);
  EXPECT_GE(monotonic_ns(), clock.cycle_start_ns());
}

TEST(PeriodicClock, MissedPeriodsAreSkippedAndCounted) {
  const std::int64_t period = 1'000'000;
  // Start 10 periods in the past: the first wait returns at once and skips the backlog.
  PeriodicClock clock(period, monotonic_ns() - 10 * period);
  const std::int64_t late = clock.wait_next();
  EXPECT_GE(late, 8 * period);
  EXPECT_GE(clock.skipped_cycles(), 8u);
  clock.wait_next();
  EXPECT_LT(clock.skipped_cycles(), 12u);
}

}  // namespace
}  // namespace mrac::rt
