#include "mrac/planning/sine.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "mrac/common/units.hpp"
#include "sampled_limits.hpp"

namespace mrac::planning {
namespace {

constexpr double kPi = std::numbers::pi;

SineJoint paper_slow() { return {0.0, rad_from_deg(30.0), 20.0, 0.0}; }

TEST(Sine, MatchesEquation19AtQuarterPeriods) {
  const SineJoint sine = paper_slow();

  EXPECT_NEAR(sine_setpoint(sine, 0.0).position_rad, 0.0, 1e-15);
  EXPECT_NEAR(deg_from_rad(sine_setpoint(sine, 5.0).position_rad), 30.0, 1e-12);
  EXPECT_NEAR(deg_from_rad(sine_setpoint(sine, 10.0).position_rad), 0.0, 1e-12);
  EXPECT_NEAR(deg_from_rad(sine_setpoint(sine, 15.0).position_rad), -30.0, 1e-12);
  EXPECT_NEAR(deg_from_rad(sine_setpoint(sine, 5.0).acceleration_rad_s2),
              -30.0 * std::pow(2 * kPi / 20.0, 2), 1e-12);
}

TEST(Sine, VelocityAndAccelerationAreTheExactDerivatives) {
  const SineJoint sine{0.1, 0.4, 3.0, 0.7};

  const auto peaks = test::sample_peaks([&](double t) { return sine_setpoint(sine, t); }, 0.0, 6.0);

  EXPECT_LT(peaks.velocity_mismatch, 1e-7);
  EXPECT_LT(peaks.acceleration_mismatch, 1e-7);
  EXPECT_NEAR(peaks.velocity_rad_s, sine_peak_velocity_rad_s(sine), 1e-4);
  EXPECT_NEAR(peaks.acceleration_rad_s2, sine_peak_acceleration_rad_s2(sine), 1e-4);
}

TEST(Sine, HoldsItsStartPositionAtRestBeforeTimeZero) {
  const SineJoint sine{0.2, 0.5, 10.0, 0.3};

  const Setpoint before = sine_setpoint(sine, -1.0);

  EXPECT_DOUBLE_EQ(before.position_rad, 0.2 + 0.5 * std::sin(0.3));
  EXPECT_DOUBLE_EQ(before.position_rad, sine_setpoint(sine, 0.0).position_rad);
  EXPECT_EQ(before.velocity_rad_s, 0.0);
  EXPECT_EQ(before.acceleration_rad_s2, 0.0);
}

TEST(Sine, VelocityStepsAtTimeZeroAsInThePaper) {
  const SineJoint sine = paper_slow();

  const double jump_rad_s =
      sine_setpoint(sine, 0.0).velocity_rad_s - sine_setpoint(sine, -1e-9).velocity_rad_s;

  EXPECT_NEAR(jump_rad_s, rad_from_deg(30.0) * 2 * kPi / 20.0, 1e-12);
}

TEST(Sine, PeaksScaleWithAmplitudeAndFrequency) {
  const SineJoint slow = paper_slow();
  SineJoint fast = slow;
  fast.period_s = 10.0;

  EXPECT_NEAR(sine_peak_velocity_rad_s(fast), 2.0 * sine_peak_velocity_rad_s(slow), 1e-15);
  EXPECT_NEAR(sine_peak_acceleration_rad_s2(fast), 4.0 * sine_peak_acceleration_rad_s2(slow),
              1e-15);
  SineJoint negative = slow;
  negative.amplitude_rad = -slow.amplitude_rad;
  EXPECT_DOUBLE_EQ(sine_peak_velocity_rad_s(negative), sine_peak_velocity_rad_s(slow));
}

}  // namespace
}  // namespace mrac::planning
