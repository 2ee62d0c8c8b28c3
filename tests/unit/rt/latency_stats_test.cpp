#include "mrac/rt/latency_stats.hpp"

#include <gtest/gtest.h>

namespace mrac::rt {
namespace {

TEST(LatencyStats, PercentilesOfOneToThousand) {
  LatencyStats stats(1000);
  for (int i = 1; i <= 1000; ++i) {
    stats.add(i * 1000);
  }
  const auto p = stats.percentiles(1000.0);
  EXPECT_EQ(p.count, 1000u);
  EXPECT_DOUBLE_EQ(p.p50, 500.0);
  EXPECT_DOUBLE_EQ(p.p90, 900.0);
  EXPECT_DOUBLE_EQ(p.p99, 990.0);
  EXPECT_DOUBLE_EQ(p.p999, 999.0);
  EXPECT_DOUBLE_EQ(p.max, 1000.0);
  EXPECT_DOUBLE_EQ(p.mean, 500.5);
}

TEST(LatencyStats, KeepsTheMostRecentSamplesButCountsAll) {
  LatencyStats stats(10);
  for (int i = 0; i < 100; ++i) {
    stats.add(i);
  }
  const auto p = stats.percentiles();
  EXPECT_EQ(p.count, 100u);
  EXPECT_DOUBLE_EQ(p.max, 99.0);
  EXPECT_DOUBLE_EQ(p.p50, 94.0);  // samples 90..99
}

TEST(LatencyStats, EmptyGivesZeros) {
  LatencyStats stats(4);
  EXPECT_EQ(stats.percentiles().count, 0u);
}

}  // namespace
}  // namespace mrac::rt
