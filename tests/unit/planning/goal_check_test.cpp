#include "mrac/planning/goal_check.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mrac/common/units.hpp"

namespace mrac::planning {
namespace {

using ::testing::HasSubstr;

ArmLimits arm4_like() {
  ArmLimits limits{};
  for (auto& l : limits) {
    l = {rad_from_deg(-120.0), rad_from_deg(120.0), rad_from_deg(180.0), rad_from_deg(360.0),
         rad_from_deg(3600.0)};
  }
  limits[0].min_position_rad = rad_from_deg(-170.0);
  limits[0].max_position_rad = rad_from_deg(170.0);
  return limits;
}

SineJoints paper_sine(double period_s) {
  SineJoints sine{};
  for (auto& s : sine) {
    s = {0.0, rad_from_deg(30.0), period_s, 0.0};
  }
  return sine;
}

TEST(GoalCheck, AcceptsGoalsInsideTheLimitsIncludingTheEdges) {
  const JointArray goal = {rad_from_deg(170.0), rad_from_deg(-120.0), 0.0, rad_from_deg(119.9)};

  EXPECT_TRUE(check_goal(goal, arm4_like()).ok());
}

TEST(GoalCheck, OutsideTheLimitsNamesJointValueAndLimits) {
  const JointArray goal = {0.0, rad_from_deg(130.0), 0.0, 0.0};

  const GoalCheck check = check_goal(goal, arm4_like());

  EXPECT_EQ(check.rejection, Rejection::kOutsideLimits);
  EXPECT_EQ(check.joint, 2);
  const std::string reason = describe(check);
  EXPECT_THAT(reason, HasSubstr("joint 2"));
  EXPECT_THAT(reason, HasSubstr("130.00°"));
  EXPECT_THAT(reason, HasSubstr("-120.00°"));
  EXPECT_THAT(reason, HasSubstr("120.00°"));
  EXPECT_THAT(reason, HasSubstr("outside the joint limits"));
}

TEST(GoalCheck, NonFiniteGoalIsRejectedWithItsJoint) {
  const JointArray goal = {0.0, 0.0, std::numeric_limits<double>::quiet_NaN(), 0.0};

  const GoalCheck check = check_goal(goal, arm4_like());

  EXPECT_EQ(check.rejection, Rejection::kNotFinite);
  const std::string reason = describe(check);
  EXPECT_THAT(reason, HasSubstr("joint 3"));
  EXPECT_THAT(reason, HasSubstr("nan"));
  EXPECT_THAT(reason, HasSubstr("not finite"));
  EXPECT_THAT(reason, HasSubstr("-120.00°"));
}

TEST(GoalCheck, InfiniteGoalIsRejected) {
  const JointArray goal = {-std::numeric_limits<double>::infinity(), 0.0, 0.0, 0.0};

  EXPECT_EQ(check_goal(goal, arm4_like()).rejection, Rejection::kNotFinite);
}

TEST(GoalCheck, VelocityScaleMustBeInZeroOne) {
  EXPECT_TRUE(check_velocity_scale(1.0).ok());
  EXPECT_TRUE(check_velocity_scale(0.05).ok());
  EXPECT_EQ(check_velocity_scale(0.0).rejection, Rejection::kVelocityScale);
  EXPECT_EQ(check_velocity_scale(1.5).rejection, Rejection::kVelocityScale);
  EXPECT_EQ(check_velocity_scale(std::nan("")).rejection, Rejection::kNotFinite);
  EXPECT_THAT(describe(check_velocity_scale(1.5)), HasSubstr("1.5"));
}

TEST(GoalCheck, ThePapersSinusoidsAreAccepted) {
  EXPECT_TRUE(check_sine(paper_sine(20.0), arm4_like()).ok());
  EXPECT_TRUE(check_sine(paper_sine(10.0), arm4_like()).ok());
}

TEST(GoalCheck, TooFastASinusoidIsRejectedForVelocity) {
  SineJoints sine = paper_sine(10.0);
  sine[3].period_s = 0.9;  // 30°·2π/0.9 s = 209°/s > 180°/s

  const GoalCheck check = check_sine(sine, arm4_like());

  EXPECT_EQ(check.rejection, Rejection::kSineVelocity);
  EXPECT_EQ(check.joint, 4);
  EXPECT_THAT(describe(check), HasSubstr("209.44°/s"));
  EXPECT_THAT(describe(check), HasSubstr("180.00°/s"));
}

TEST(GoalCheck, SinusoidAccelerationIsBounded) {
  SineJoints sine = paper_sine(20.0);
  sine[1].amplitude_rad = rad_from_deg(5.0);
  sine[1].period_s = 0.5;  // 5°·(2π/0.5)² = 790°/s² > 360°/s², 62.8°/s < 180°/s

  EXPECT_EQ(check_sine(sine, arm4_like()).rejection, Rejection::kSineAcceleration);
}

TEST(GoalCheck, SinusoidLeavingTheJointRangeIsRejected) {
  SineJoints sine = paper_sine(20.0);
  sine[2].offset_rad = rad_from_deg(100.0);

  const GoalCheck check = check_sine(sine, arm4_like());

  EXPECT_EQ(check.rejection, Rejection::kSineOutsideLimits);
  EXPECT_EQ(check.joint, 3);
  EXPECT_THAT(describe(check), HasSubstr("130.00°"));
}

TEST(GoalCheck, SinusoidPeriodAndFinitenessAreChecked) {
  SineJoints sine = paper_sine(20.0);
  sine[0].period_s = 0.0;
  EXPECT_EQ(check_sine(sine, arm4_like()).rejection, Rejection::kSinePeriod);
  sine[0].period_s = 20.0;
  sine[0].phase_rad = std::numeric_limits<double>::infinity();
  EXPECT_EQ(check_sine(sine, arm4_like()).rejection, Rejection::kNotFinite);
}

TEST(GoalCheck, DurationMustBeFiniteAndNonNegative) {
  EXPECT_TRUE(check_duration(0.0).ok());
  EXPECT_EQ(check_duration(-1.0).rejection, Rejection::kDuration);
  EXPECT_EQ(check_duration(std::nan("")).rejection, Rejection::kNotFinite);
}

}  // namespace
}  // namespace mrac::planning
