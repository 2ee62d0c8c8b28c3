#include "mrac/planning/planner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "count_allocations.hpp"
#include "mrac/common/units.hpp"

namespace mrac::planning {
namespace {

constexpr double kPeriod_s = 0.01;

ArmLimits arm_limits() {
  ArmLimits limits{};
  for (auto& l : limits) {
    l = {rad_from_deg(-120.0), rad_from_deg(120.0), rad_from_deg(180.0), rad_from_deg(360.0),
         rad_from_deg(3600.0)};
  }
  return limits;
}

SineJoints paper_sine(double period_s) {
  SineJoints sine{};
  for (auto& s : sine) {
    s = {0.0, rad_from_deg(30.0), period_s, 0.0};
  }
  return sine;
}

MeasuredJoints measured_from(const PlannedCycle& cycle) {
  MeasuredJoints out{};
  for (std::size_t i = 0; i < kJointCount; ++i) {
    out[i] = {cycle.joints[i].position_rad, cycle.joints[i].velocity_rad_s};
  }
  return out;
}

TEST(Planner, SineTimeIsCountedFromTheStartCycle) {
  Planner planner(arm_limits(), kPeriod_s);
  const std::uint64_t seq0 = 1234;
  ASSERT_TRUE(planner.start_sine(paper_sine(20.0), 0.0, seq0).ok());

  for (std::uint64_t seq = seq0; seq < seq0 + 3000; seq += 37) {
    const PlannedCycle cycle = planner.sample(seq);
    const double t_s = static_cast<double>(seq - seq0) * kPeriod_s;
    EXPECT_EQ(cycle.mode, MotionMode::kSine);
    for (const Setpoint& joint : cycle.joints) {
      EXPECT_DOUBLE_EQ(joint.position_rad,
                       rad_from_deg(30.0) * std::sin(2 * std::numbers::pi * t_s / 20.0));
    }
  }
  EXPECT_EQ(planner.sample(seq0 - 5).joints[0].position_rad, 0.0);
  EXPECT_TRUE(std::isinf(planner.segment_duration_s()));
}

TEST(Planner, ControlledStopFromTheMeasuredStateThenHold) {
  Planner planner(arm_limits(), kPeriod_s);
  ASSERT_TRUE(planner.start_sine(paper_sine(10.0), 0.0, 0).ok());
  const std::uint64_t stop_seq = 100;  // t = 1 s: near the peak velocity
  const MeasuredJoints measured = measured_from(planner.sample(stop_seq));

  planner.stop(measured, stop_seq);

  EXPECT_EQ(planner.sample(stop_seq + 1).mode, MotionMode::kControlledStop);
  const auto end_seq =
      stop_seq + static_cast<std::uint64_t>(std::ceil(planner.segment_duration_s() / kPeriod_s));
  const PlannedCycle held = planner.sample(end_seq + 10);
  EXPECT_EQ(held.mode, MotionMode::kHold);
  for (std::size_t i = 0; i < kJointCount; ++i) {
    EXPECT_EQ(held.joints[i].velocity_rad_s, 0.0);
    // A short stop: well under 2° of travel after the command.
    EXPECT_LT(std::abs(deg_from_rad(held.joints[i].position_rad - measured[i].position_rad)), 2.0);
    double previous_a = 0.0;
    for (std::uint64_t seq = stop_seq; seq <= end_seq; ++seq) {
      const double a = planner.sample(seq).joints[i].acceleration_rad_s2;
      EXPECT_LE(std::abs(a), rad_from_deg(360.0) * (1 + 1e-9));
      EXPECT_LE(std::abs(a - previous_a), rad_from_deg(3600.0) * kPeriod_s * (1 + 1e-9));
      previous_a = a;
    }
  }
}

TEST(Planner, MoveStartsFromTheCurrentSetpointStateAndArrives) {
  Planner planner(arm_limits(), kPeriod_s);
  ASSERT_TRUE(planner.start_sine(paper_sine(10.0), 0.0, 0).ok());
  const std::uint64_t switch_seq = 130;
  const PlannedCycle before = planner.sample(switch_seq);
  const JointArray goal = {rad_from_deg(20.0), rad_from_deg(-40.0), rad_from_deg(5.0), 0.0};

  ASSERT_TRUE(planner.start_move(goal, 0.5, switch_seq).ok());

  const PlannedCycle after = planner.sample(switch_seq);
  for (std::size_t i = 0; i < kJointCount; ++i) {
    EXPECT_DOUBLE_EQ(after.joints[i].position_rad, before.joints[i].position_rad);
    EXPECT_DOUBLE_EQ(after.joints[i].velocity_rad_s, before.joints[i].velocity_rad_s);
    EXPECT_DOUBLE_EQ(after.joints[i].acceleration_rad_s2, before.joints[i].acceleration_rad_s2);
  }
  EXPECT_EQ(planner.sample(switch_seq + 1).mode, MotionMode::kPointToPoint);
  const auto end_seq =
      switch_seq + static_cast<std::uint64_t>(std::ceil(planner.segment_duration_s() / kPeriod_s));
  const PlannedCycle end = planner.sample(end_seq);
  EXPECT_EQ(end.mode, MotionMode::kHold);
  for (std::size_t i = 0; i < kJointCount; ++i) {
    EXPECT_EQ(end.joints[i].position_rad, goal[i]);
  }
}

TEST(Planner, RejectedRequestsLeaveTheTrajectoryUnchanged) {
  Planner planner(arm_limits(), kPeriod_s);
  ASSERT_TRUE(planner.start_sine(paper_sine(20.0), 0.0, 0).ok());
  const PlannedCycle before = planner.sample(250);

  const GoalCheck bad_goal = planner.start_move({0.0, rad_from_deg(150.0), 0.0, 0.0}, 1.0, 200);
  const GoalCheck bad_scale = planner.start_move({0.0, 0.0, 0.0, 0.0}, 2.0, 200);
  SineJoints fast = paper_sine(0.5);
  const GoalCheck bad_sine = planner.start_sine(fast, 0.0, 200);

  EXPECT_EQ(bad_goal.rejection, Rejection::kOutsideLimits);
  EXPECT_EQ(bad_scale.rejection, Rejection::kVelocityScale);
  EXPECT_EQ(bad_sine.rejection, Rejection::kSineVelocity);
  EXPECT_EQ(planner.sample(250).joints[2].position_rad, before.joints[2].position_rad);
  EXPECT_EQ(planner.sample(250).mode, MotionMode::kSine);
}

TEST(Planner, BoundedSineBrakesAtItsEndAndHolds) {
  Planner planner(arm_limits(), kPeriod_s);
  ASSERT_TRUE(planner.start_sine(paper_sine(10.0), 3.0, 0).ok());  // ends near -peak speed

  const double end_s = planner.segment_duration_s();
  EXPECT_GT(end_s, 3.0);
  const auto end_seq = static_cast<std::uint64_t>(std::ceil(end_s / kPeriod_s));
  EXPECT_EQ(planner.sample(299).mode, MotionMode::kSine);
  EXPECT_EQ(planner.sample(end_seq).mode, MotionMode::kHold);
  EXPECT_EQ(planner.sample(end_seq).joints[0].velocity_rad_s, 0.0);
  // The brake continues the sine's motion without a step.
  const Setpoint at_end = planner.sample(300).joints[0];
  const Setpoint sine_end = sine_setpoint(paper_sine(10.0)[0], 3.0);
  EXPECT_DOUBLE_EQ(at_end.velocity_rad_s, sine_end.velocity_rad_s);
}

TEST(Planner, SineFromCurrentStartsWhereTheSetpointIs) {
  Planner planner(arm_limits(), kPeriod_s);
  planner.hold({0.1, 0.2, -0.3, 0.4}, 0);

  const JointArray amplitude = {0.1, 0.1, 0.1, 0.1};
  const JointArray phase = {0.0, 0.5, 1.0, -1.0};
  ASSERT_TRUE(planner.start_sine_from_current(amplitude, phase, 8.0, 0.0, 50).ok());

  const PlannedCycle start = planner.sample(50);
  EXPECT_NEAR(start.joints[0].position_rad, 0.1, 1e-15);
  EXPECT_NEAR(start.joints[2].position_rad, -0.3, 1e-15);
  EXPECT_NEAR(start.joints[3].position_rad, 0.4, 1e-15);
}

TEST(Planner, HoldCurrentFreezesThePosition) {
  Planner planner(arm_limits(), kPeriod_s);
  ASSERT_TRUE(planner.start_sine(paper_sine(20.0), 0.0, 0).ok());
  const double at_500 = planner.sample(500).joints[1].position_rad;

  planner.hold_current(500);

  EXPECT_EQ(planner.sample(800).joints[1].position_rad, at_500);
  EXPECT_EQ(planner.sample(800).mode, MotionMode::kHold);
}

TEST(Planner, BrakeAndHoldComesToRestWithoutAVelocityStep) {
  Planner planner(arm_limits(), kPeriod_s);
  ASSERT_TRUE(planner.start_sine(paper_sine(10.0), 0.0, 0).ok());
  const PlannedCycle moving = planner.sample(40);

  planner.brake_and_hold(40);

  EXPECT_DOUBLE_EQ(planner.sample(40).joints[0].velocity_rad_s, moving.joints[0].velocity_rad_s);
  EXPECT_EQ(planner.sample(41).mode, MotionMode::kHold);
  EXPECT_GT(planner.segment_duration_s(), 0.0);
  const auto end_seq =
      40 + static_cast<std::uint64_t>(std::ceil(planner.segment_duration_s() / kPeriod_s));
  EXPECT_EQ(planner.sample(end_seq).joints[0].velocity_rad_s, 0.0);
}

TEST(Planner, SamplingAndPlanningNeverAllocate) {
  Planner planner(arm_limits(), kPeriod_s);
  const long before = counted_allocations();

  double sum = 0.0;
  (void)planner.start_sine(paper_sine(20.0), 5.0, 0);
  for (std::uint64_t seq = 0; seq < 200; ++seq) {
    sum += planner.sample(seq).joints[0].position_rad;
  }
  (void)planner.start_move({0.1, 0.2, 0.3, 0.4}, 1.0, 200);
  for (std::uint64_t seq = 200; seq < 400; ++seq) {
    sum += planner.sample(seq).joints[1].position_rad;
  }
  planner.stop(measured_from(planner.sample(400)), 400);
  sum += planner.sample(450).joints[2].position_rad;

  EXPECT_EQ(counted_allocations(), before);
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
}  // namespace mrac::planning
