#include "mrac/drive/bus_load.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mrac::drive {
namespace {

TEST(FrameBits, WorstCaseStuffedLengths) {
  // 8n + 47 + floor((34 + 8n - 1) / 4)
  EXPECT_EQ(frame_bits_worst_case(0), 55u);
  EXPECT_EQ(frame_bits_worst_case(1), 65u);
  EXPECT_EQ(frame_bits_worst_case(2), 75u);
  EXPECT_EQ(frame_bits_worst_case(4), 95u);
  EXPECT_EQ(frame_bits_worst_case(6), 115u);
  EXPECT_EQ(frame_bits_worst_case(8), 135u);
}

TEST(CycleTraffic, DefaultMappingIsThirteenFrames) {
  const CycleTraffic traffic = cycle_traffic(Mapping::kDefault);
  EXPECT_EQ(traffic.frames, 13u);
  EXPECT_EQ(traffic.bits, 55u + 4 * 95u + 4 * 135u + 4 * 115u);  // 1435
}

TEST(CycleTraffic, PackedMappingIsSixFrames) {
  const CycleTraffic traffic = cycle_traffic(Mapping::kPacked);
  EXPECT_EQ(traffic.frames, 6u);
  EXPECT_EQ(traffic.bits, 55u + 135u + 4 * 135u);  // 730
}

TEST(BusLoad, AtOneMegabitPerSecond) {
  EXPECT_NEAR(bus_load(Mapping::kDefault, 100.0, 1e6), 0.1435, 1e-12);
  EXPECT_NEAR(bus_load(Mapping::kDefault, 500.0, 1e6), 0.7175, 1e-12);
  EXPECT_NEAR(bus_load(Mapping::kDefault, 1000.0, 1e6), 1.435, 1e-12);
  EXPECT_NEAR(bus_load(Mapping::kPacked, 100.0, 1e6), 0.073, 1e-12);
  EXPECT_NEAR(bus_load(Mapping::kPacked, 500.0, 1e6), 0.365, 1e-12);
  EXPECT_NEAR(bus_load(Mapping::kPacked, 1000.0, 1e6), 0.73, 1e-12);
}

TEST(BusLoad, ScalesWithBitrateAndRejectsNoBitrate) {
  EXPECT_NEAR(bus_load(Mapping::kPacked, 1000.0, 500e3), 1.46, 1e-12);
  EXPECT_TRUE(std::isinf(bus_load(Mapping::kPacked, 1000.0, 0.0)));
}

}  // namespace
}  // namespace mrac::drive
