// The simulator's grouping of foreign datagrams into bursts (docs/can-protocol.md): one warning when a burst
// starts, one line when it ends, on a simulated clock.
#include "count_bursts.hpp"

#include <gtest/gtest.h>

namespace mrac::arm_sim {
namespace {

using Edge = CountBursts::Edge;

constexpr std::int64_t kMs = 1'000'000;

TEST(CountBursts, NothingHappensWhileTheCountStandsStill) {
  CountBursts bursts(1000 * kMs);

  const Edge at_start = bursts.update(0, 0);
  const Edge later = bursts.update(0, 5000 * kMs);

  EXPECT_EQ(at_start, Edge::kNone);
  EXPECT_EQ(later, Edge::kNone);
  EXPECT_FALSE(bursts.active());
}

TEST(CountBursts, AFloodIsOneStartAndOneEndWithItsCountAndSpan) {
  CountBursts bursts(1000 * kMs);
  int started = 0;
  int ended = 0;
  const auto count = [&](Edge edge) {
    started += edge == Edge::kStarted ? 1 : 0;
    ended += edge == Edge::kEnded ? 1 : 0;
  };

  // 100 datagrams every 5 ms for 1 s, then quiet for 2 s.
  for (std::int64_t t = 0; t <= 1000; t += 5) {
    count(bursts.update(static_cast<std::uint64_t>(t / 5 + 1) * 100, (10'000 + t) * kMs));
  }
  const bool active_during = bursts.active();
  for (std::int64_t t = 1005; t <= 3000; t += 5) {
    count(bursts.update(20'100, (10'000 + t) * kMs));
  }

  EXPECT_TRUE(active_during);
  EXPECT_EQ(started, 1);
  EXPECT_EQ(ended, 1);
  EXPECT_FALSE(bursts.active());
  EXPECT_EQ(bursts.burst_count(), 20'100U);
  EXPECT_EQ(bursts.burst_span_ns(), 1000 * kMs);
  EXPECT_EQ(bursts.total(), 20'100U);
}

TEST(CountBursts, TheEndComesOnlyAfterTheQuietTime) {
  CountBursts bursts(1000 * kMs);
  ASSERT_EQ(bursts.update(3, 0), Edge::kStarted);

  const Edge just_before = bursts.update(3, 999 * kMs);
  const Edge at_quiet_time = bursts.update(3, 1000 * kMs);
  const Edge after = bursts.update(3, 1001 * kMs);

  EXPECT_EQ(just_before, Edge::kNone);
  EXPECT_EQ(at_quiet_time, Edge::kEnded);
  EXPECT_EQ(after, Edge::kNone) << "an end is reported once";
}

TEST(CountBursts, TheNextBurstCountsOnlyItsOwnDatagrams) {
  CountBursts bursts(1000 * kMs);
  ASSERT_EQ(bursts.update(50, 0), Edge::kStarted);
  ASSERT_EQ(bursts.update(50, 1500 * kMs), Edge::kEnded);

  const Edge second = bursts.update(58, 4000 * kMs);
  const std::uint64_t in_second = bursts.burst_count();

  EXPECT_EQ(second, Edge::kStarted);
  EXPECT_EQ(in_second, 8U);
  EXPECT_EQ(bursts.total(), 58U);
  EXPECT_EQ(bursts.burst_span_ns(), 0);
}

}  // namespace
}  // namespace mrac::arm_sim
