#include "mrac/planning/synchronised_move.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mrac/common/units.hpp"
#include "sampled_limits.hpp"

namespace mrac::planning {
namespace {

constexpr double kTolerance = 1e-9;

ArmLimits test_limits() {
  ArmLimits limits{};
  const std::array<double, kJointCount> velocity = {3.0, 2.0, 2.5, 3.0};
  for (std::size_t i = 0; i < kJointCount; ++i) {
    limits[i] = {-2.0, 2.0, velocity[i], 6.0 + static_cast<double>(i), 60.0};
  }
  return limits;
}

JointSetpoints at_rest(const JointArray& position_rad) {
  JointSetpoints out{};
  for (std::size_t i = 0; i < kJointCount; ++i) {
    out[i] = {position_rad[i], 0.0, 0.0};
  }
  return out;
}

TEST(Septic, PeakConstantsMatchDenseSampling) {
  double velocity = 0.0;
  double acceleration = 0.0;
  double jerk = 0.0;
  for (int k = 0; k <= 1'000'000; ++k) {
    const SepticPoint p = septic(k * 1e-6);
    velocity = std::max(velocity, std::abs(p.ds));
    acceleration = std::max(acceleration, std::abs(p.d2s));
    jerk = std::max(jerk, std::abs(p.d3s));
  }

  EXPECT_NEAR(velocity, kSepticPeakVelocity, 1e-9);
  EXPECT_NEAR(acceleration, kSepticPeakAcceleration, 1e-9);
  EXPECT_NEAR(jerk, kSepticPeakJerk, 1e-9);
}

TEST(Septic, DerivativesMatchFiniteDifferencesAndEndsAreAtRest) {
  const double h = 1e-6;
  for (double tau = 0.01; tau < 1.0; tau += 0.0137) {
    const SepticPoint before = septic(tau - h);
    const SepticPoint now = septic(tau);
    const SepticPoint after = septic(tau + h);
    EXPECT_NEAR(now.ds, (after.s - before.s) / (2 * h), 1e-7) << tau;
    EXPECT_NEAR(now.d2s, (after.ds - before.ds) / (2 * h), 1e-6) << tau;
    EXPECT_NEAR(now.d3s, (after.d2s - before.d2s) / (2 * h), 1e-5) << tau;
  }
  const SepticPoint end = septic(1.0);
  EXPECT_EQ(end.s, 1.0);
  EXPECT_EQ(septic(0.0).s, 0.0);
  EXPECT_NEAR(septic(1.0 - 1e-9).d3s, 0.0, 1e-6);  // jerk is continuous too
}

TEST(SynchronisedMove, RandomMovesRespectEveryLimitAndArriveTogether) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> position(-1.9, 1.9);
  std::uniform_real_distribution<double> scale(0.1, 1.0);
  const ArmLimits limits = test_limits();
  for (int trial = 0; trial < 100; ++trial) {
    JointArray start{};
    JointArray goal{};
    for (std::size_t i = 0; i < kJointCount; ++i) {
      start[i] = position(rng);
      goal[i] = position(rng);
    }
    const double velocity_scale = scale(rng);

    const SynchronisedMove move(at_rest(start), goal, limits, velocity_scale);

    ASSERT_EQ(move.brake_duration_s(), 0.0);
    bool some_joint_at_a_limit = false;
    for (std::size_t i = 0; i < kJointCount; ++i) {
      const auto peaks = test::sample_peaks([&](double t) { return move.sample(t)[i]; }, 0.0,
                                            move.duration_s() + 0.01);
      const JointLimits& l = limits[i];
      EXPECT_LE(peaks.velocity_rad_s, velocity_scale * l.velocity_rad_s * (1 + kTolerance));
      EXPECT_LE(peaks.acceleration_rad_s2, l.acceleration_rad_s2 * (1 + kTolerance));
      EXPECT_LE(peaks.jerk_rad_s3, l.jerk_rad_s3 * (1 + kTolerance));
      EXPECT_LT(peaks.velocity_mismatch, 1e-6);
      EXPECT_LT(peaks.acceleration_mismatch, 1e-5);
      // The shortest duration: the limiting joint uses at least 98% of one of its limits at
      // 1 kHz sampling.
      some_joint_at_a_limit = some_joint_at_a_limit ||
                              peaks.velocity_rad_s > 0.98 * velocity_scale * l.velocity_rad_s ||
                              peaks.acceleration_rad_s2 > 0.98 * l.acceleration_rad_s2 ||
                              peaks.jerk_rad_s3 > 0.98 * l.jerk_rad_s3;
      // Together: every joint still short of its goal until the common end, exactly there after.
      const double before_end = move.sample(0.999 * move.duration_s())[i].position_rad;
      if (std::abs(goal[i] - start[i]) > 1e-3) {
        EXPECT_GT(std::abs(goal[i] - before_end), 0.0);
      }
      const Setpoint end = move.sample(move.duration_s())[i];
      EXPECT_EQ(end.position_rad, goal[i]);
      EXPECT_EQ(end.velocity_rad_s, 0.0);
      EXPECT_EQ(end.acceleration_rad_s2, 0.0);
    }
    EXPECT_TRUE(some_joint_at_a_limit) << "trial " << trial;
  }
}

TEST(SynchronisedMove, EveryJointIsAtTheSameFractionOfItsTravel) {
  const JointArray start = {0.0, 1.0, -1.0, 0.5};
  const JointArray goal = {1.5, 0.2, -1.0, -0.5};
  const SynchronisedMove move(at_rest(start), goal, test_limits(), 1.0);

  for (double fraction : {0.1, 0.37, 0.5, 0.8}) {
    const JointSetpoints now = move.sample(fraction * move.duration_s());
    const double s0 = (now[0].position_rad - start[0]) / (goal[0] - start[0]);
    for (std::size_t i : {1U, 3U}) {
      EXPECT_NEAR((now[i].position_rad - start[i]) / (goal[i] - start[i]), s0, 1e-12);
    }
    EXPECT_EQ(now[2].position_rad, -1.0);  // no travel: it holds
  }
}

TEST(SynchronisedMove, ZeroTravelArrivesImmediately) {
  const JointArray here = {0.1, 0.2, 0.3, 0.4};

  const SynchronisedMove move(at_rest(here), here, test_limits(), 1.0);

  EXPECT_EQ(move.duration_s(), 0.0);
  EXPECT_EQ(move.sample(0.0)[3].position_rad, 0.4);
}

TEST(SynchronisedMove, FromAMovingStateItBrakesFirstWithContinuousAcceleration) {
  const ArmLimits limits = test_limits();
  JointSetpoints start = at_rest({0.0, 0.5, -0.5, 1.0});
  start[0] = {0.0, 1.2, -2.0};
  start[2] = {-0.5, -0.8, 1.0};
  const JointArray goal = {-1.0, 0.5, 1.0, 1.0};

  const SynchronisedMove move(start, goal, limits, 1.0);

  EXPECT_GT(move.brake_duration_s(), 0.0);
  for (std::size_t i = 0; i < kJointCount; ++i) {
    EXPECT_DOUBLE_EQ(move.sample(0.0)[i].acceleration_rad_s2, start[i].acceleration_rad_s2);
    const auto peaks = test::sample_peaks([&](double t) { return move.sample(t)[i]; }, 0.0,
                                          move.duration_s() + 0.01);
    EXPECT_LE(peaks.velocity_rad_s, limits[i].velocity_rad_s * (1 + kTolerance)) << i;
    EXPECT_LE(peaks.acceleration_rad_s2, limits[i].acceleration_rad_s2 * (1 + kTolerance)) << i;
    EXPECT_LE(peaks.jerk_rad_s3, limits[i].jerk_rad_s3 * (1 + 1e-6)) << i;
    EXPECT_EQ(move.sample(move.duration_s())[i].position_rad, goal[i]);
  }
  // Joint 2 (index 1) was at rest at its goal: it never moves.
  EXPECT_EQ(move.sample(0.5 * move.duration_s())[1].position_rad, 0.5);
}

TEST(SynchronisedMove, EndsWithinATenthOfADegreeOfTheGoalOnTheCycleGrid) {
  const JointArray goal = {rad_from_deg(45.0), rad_from_deg(-30.0), rad_from_deg(60.0),
                           rad_from_deg(10.0)};
  const SynchronisedMove move(at_rest({0.0, 0.0, 0.0, 0.0}), goal, test_limits(), 0.5);

  const double first_cycle_after_end_s = std::ceil(move.duration_s() / 0.01) * 0.01;
  const JointSetpoints end = move.sample(first_cycle_after_end_s);

  for (std::size_t i = 0; i < kJointCount; ++i) {
    EXPECT_LT(std::abs(deg_from_rad(end[i].position_rad - goal[i])), 0.1);
  }
}

}  // namespace
}  // namespace mrac::planning
