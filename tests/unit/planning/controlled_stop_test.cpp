#include "mrac/planning/controlled_stop.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "sampled_limits.hpp"

namespace mrac::planning {
namespace {

constexpr double kAccelerationLimit = 6.0;  // rad/s²
constexpr double kJerkLimit = 60.0;         // rad/s³
constexpr double kTolerance = 1e-9;

ControlledStop stop_from(double velocity_rad_s, double acceleration_rad_s2 = 0.0) {
  return ControlledStop({0.5, velocity_rad_s, acceleration_rad_s2}, kAccelerationLimit, kJerkLimit);
}

TEST(ControlledStop, AtRestItHoldsAtOnce) {
  const ControlledStop stop = stop_from(0.0);

  EXPECT_EQ(stop.duration_s(), 0.0);
  EXPECT_EQ(stop.sample(0.3).position_rad, 0.5);
  EXPECT_EQ(stop.sample(0.3).velocity_rad_s, 0.0);
}

TEST(ControlledStop, SlowStopIsTriangularWithClosedFormTimeAndDistance) {
  // v0 < a²/j: the acceleration never reaches its limit; T = 2√(v0/j), d = v0·T/2.
  const double v0 = 0.3;
  const ControlledStop stop = stop_from(v0);

  const double expected_s = 2.0 * std::sqrt(v0 / kJerkLimit);
  EXPECT_NEAR(stop.duration_s(), expected_s, 1e-12);
  EXPECT_NEAR(stop.final_position_rad() - 0.5, v0 * expected_s / 2.0, 1e-12);
}

TEST(ControlledStop, FastStopIsTrapezoidalWithClosedFormTimeAndDistance) {
  // v0 > a²/j: T = v0/a + a/j, and by symmetry d = v0·T/2.
  const double v0 = -2.0;
  const ControlledStop stop = stop_from(v0);

  const double expected_s = std::abs(v0) / kAccelerationLimit + kAccelerationLimit / kJerkLimit;
  EXPECT_NEAR(stop.duration_s(), expected_s, 1e-12);
  EXPECT_NEAR(stop.final_position_rad() - 0.5, v0 * expected_s / 2.0, 1e-12);
}

TEST(ControlledStop, FromVariousVelocitiesStaysWithinLimitsAndNeverReverses) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> velocity(-4.0, 4.0);
  for (int trial = 0; trial < 200; ++trial) {
    const double v0 = velocity(rng);
    const ControlledStop stop = stop_from(v0);

    const auto peaks =
        test::sample_peaks([&](double t) { return stop.sample(t); }, 0.0, stop.duration_s() + 0.05);
    EXPECT_LE(peaks.acceleration_rad_s2, kAccelerationLimit * (1 + kTolerance)) << v0;
    EXPECT_LE(peaks.jerk_rad_s3, kJerkLimit * (1 + 1e-6)) << v0;
    EXPECT_LE(peaks.velocity_rad_s, std::abs(v0) * (1 + kTolerance)) << v0;
    EXPECT_LT(peaks.velocity_mismatch, 1e-6) << v0;
    EXPECT_LT(peaks.acceleration_mismatch, 1e-4) << v0;
    for (double t = 0.0; t <= stop.duration_s(); t += 1e-3) {
      ASSERT_GE(stop.sample(t).velocity_rad_s * v0, -1e-12) << "reversed at " << t;
    }
    const Setpoint end = stop.sample(stop.duration_s());
    EXPECT_EQ(end.velocity_rad_s, 0.0);
    EXPECT_EQ(end.acceleration_rad_s2, 0.0);
    // Continuity at the end: the last instant before rest is already at rest.
    const Setpoint just_before = stop.sample(stop.duration_s() - 1e-9);
    EXPECT_NEAR(just_before.velocity_rad_s, 0.0, 1e-9);
    EXPECT_NEAR(just_before.acceleration_rad_s2, 0.0, 1e-6);
    EXPECT_NEAR(just_before.position_rad, end.position_rad, 1e-12);
  }
}

TEST(ControlledStop, FromAnyAccelerationEndsAtRestWithContinuousAcceleration) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> velocity(-3.0, 3.0);
  std::uniform_real_distribution<double> acceleration(-kAccelerationLimit, kAccelerationLimit);
  for (int trial = 0; trial < 200; ++trial) {
    const double v0 = velocity(rng);
    const double a0 = acceleration(rng);
    const ControlledStop stop = stop_from(v0, a0);

    EXPECT_DOUBLE_EQ(stop.sample(0.0).acceleration_rad_s2, a0);
    const auto peaks =
        test::sample_peaks([&](double t) { return stop.sample(t); }, 0.0, stop.duration_s() + 0.05);
    EXPECT_LE(peaks.acceleration_rad_s2, kAccelerationLimit * (1 + kTolerance)) << v0 << " " << a0;
    EXPECT_LE(peaks.jerk_rad_s3, kJerkLimit * (1 + 1e-6)) << v0 << " " << a0;
    const Setpoint just_before = stop.sample(stop.duration_s() - 1e-9);
    EXPECT_NEAR(just_before.velocity_rad_s, 0.0, 1e-8) << v0 << " " << a0;
    EXPECT_NEAR(just_before.acceleration_rad_s2, 0.0, 1e-6) << v0 << " " << a0;
  }
}

TEST(ControlledStop, StartAccelerationBeyondTheLimitIsClamped) {
  const ControlledStop stop = stop_from(1.0, 3.0 * kAccelerationLimit);

  EXPECT_DOUBLE_EQ(stop.sample(0.0).acceleration_rad_s2, kAccelerationLimit);
  const auto peaks =
      test::sample_peaks([&](double t) { return stop.sample(t); }, 0.0, stop.duration_s());
  EXPECT_LE(peaks.acceleration_rad_s2, kAccelerationLimit * (1 + kTolerance));
}

TEST(ControlledStop, BeforeItsStartItReportsTheStartState) {
  const ControlledStop stop = stop_from(1.5);

  const Setpoint before = stop.sample(-0.2);

  EXPECT_EQ(before.position_rad, 0.5);
  EXPECT_EQ(before.velocity_rad_s, 1.5);
}

}  // namespace
}  // namespace mrac::planning
