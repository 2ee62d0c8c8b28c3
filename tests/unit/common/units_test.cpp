// Unit conversions (libs/common units.hpp).
#include "mrac/common/units.hpp"

#include <gtest/gtest.h>

namespace mrac {
namespace {

TEST(Units, DegreesAndRadiansRoundTrip) {
  EXPECT_DOUBLE_EQ(deg_from_rad(rad_from_deg(30.0)), 30.0);
  EXPECT_DOUBLE_EQ(rad_from_deg(180.0), 3.14159265358979323846);
}

TEST(Units, SecondsToNanosecondsTruncates) {
  static_assert(ns_from_s(0.2) == 200'000'000);
  EXPECT_EQ(ns_from_s(5.0), 5'000'000'000);
  EXPECT_EQ(ns_from_s(0.3), 300'000'000);
  EXPECT_EQ(ns_from_s(1.5e-9), 1);
  EXPECT_EQ(ns_from_s(-0.25), -250'000'000);
  EXPECT_EQ(ns_from_s(0.0), 0);
}

TEST(Units, MillisecondsToNanoseconds) {
  static_assert(ns_from_ms(100) == 100'000'000);
  EXPECT_EQ(ns_from_ms(50), 50'000'000);
  EXPECT_EQ(ns_from_ms(0), 0);
}

}  // namespace
}  // namespace mrac
