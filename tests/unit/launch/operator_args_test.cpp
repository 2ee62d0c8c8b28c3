#include "mrac/launch/operator_args.hpp"

#include <gtest/gtest.h>

#include "mrac/launch/variables.hpp"

namespace mrac::launch {
namespace {

TEST(ParseNumber, AcceptsFiniteDecimalsOnly) {
  EXPECT_DOUBLE_EQ(parse_number("-12.5").value(), -12.5);
  EXPECT_DOUBLE_EQ(parse_number("+3").value(), 3.0);
  EXPECT_EQ(parse_number("nan").error().message, "'nan' is not a finite number");
  EXPECT_EQ(parse_number("inf").error().message, "'inf' is not a finite number");
  EXPECT_EQ(parse_number("1x").error().message, "'1x' is not a number");
  EXPECT_EQ(parse_number("").error().message, "'' is not a number");
}

TEST(ParseTrajectory, HoldAndSineWithOptionalAmplitude) {
  EXPECT_EQ(parse_trajectory("hold")->kind, TrajectoryArg::Kind::kHold);
  const auto slow = parse_trajectory("sine:T=20");
  ASSERT_TRUE(slow.has_value());
  EXPECT_EQ(slow->kind, TrajectoryArg::Kind::kSine);
  EXPECT_DOUBLE_EQ(slow->sine.period_s, 20.0);
  EXPECT_FALSE(slow->sine.amplitude_deg.has_value());
  const auto fast = parse_trajectory("sine:T=10,A=15");
  ASSERT_TRUE(fast.has_value());
  EXPECT_DOUBLE_EQ(fast->sine.period_s, 10.0);
  EXPECT_DOUBLE_EQ(fast->sine.amplitude_deg.value(), 15.0);
}

TEST(ParseTrajectory, NegativePeriodNamesValueAndRange) {
  const auto bad = parse_trajectory("sine:T=-1");
  ASSERT_FALSE(bad.has_value());
  EXPECT_EQ(bad.error().message, "'sine:T=-1': T=-1 is out of range (0, 3600] s");
}

TEST(ParseTrajectory, RejectsUnknownShapesKeysAndMissingPeriod) {
  EXPECT_NE(parse_trajectory("square:T=1").error().message.find("is not 'hold' or"),
            std::string::npos);
  EXPECT_NE(parse_trajectory("sine:X=1").error().message.find("'X=1' is not T="),
            std::string::npos);
  EXPECT_NE(parse_trajectory("sine:A=10").error().message.find("period T=<s> is missing"),
            std::string::npos);
  EXPECT_NE(parse_trajectory("sine:T=5,A=200").error().message.find("A=200 is out of range"),
            std::string::npos);
  EXPECT_NE(parse_trajectory("sine:T=nan").error().message.find("not a finite number"),
            std::string::npos);
}

TEST(ParseGoal, FourFiniteAngles) {
  const auto goal = parse_goal_deg("10,-20.5,0,45");
  ASSERT_TRUE(goal.has_value());
  EXPECT_DOUBLE_EQ((*goal)[1], -20.5);
  EXPECT_DOUBLE_EQ((*goal)[3], 45.0);
}

TEST(ParseGoal, WrongCountOrNonFiniteIsNamed) {
  EXPECT_EQ(parse_goal_deg("1,2,3").error().message,
            "'1,2,3' has 3 value(s); expected 4 (one angle in degrees per joint)");
  EXPECT_NE(parse_goal_deg("1,2,3,4,5").error().message.find("more than 4 values"),
            std::string::npos);
  EXPECT_EQ(parse_goal_deg("1,nan,3,4").error().message,
            "'1,nan,3,4': value 2: 'nan' is not a finite number");
  EXPECT_FALSE(parse_goal_deg("1,,3,4").has_value());
}

TEST(CheckVariable, KnownVariablesAreRangeChecked) {
  EXPECT_TRUE(check_variable("law", "mrac_dr").has_value());
  EXPECT_EQ(check_variable("law", "lqr").error().message,
            "'lqr' is not one of: mrac, mrac_dr, pid, tde_ntsm");
  EXPECT_EQ(check_variable("rate_hz", "0").error().message, "0 is out of range [10, 2000] Hz");
  EXPECT_TRUE(check_variable("duration_s", "0").has_value());  // 0: until stopped
  EXPECT_EQ(check_variable("duration_s", "-1").error().message, "-1 is out of range [0, 86400] s");
  EXPECT_EQ(check_variable("domain", "233").error().message, "233 is out of range [0, 232]");
  EXPECT_FALSE(check_variable("lockstep", "yes").has_value());
  EXPECT_FALSE(check_variable("can_port_sim", "80").has_value());
  EXPECT_TRUE(check_variable("my_own_variable", "anything").has_value());
}

TEST(Substitute, ReplacesKnownAndNamesUnknown) {
  const Variables vars{{"law", "pid"}, {"joint", "3"}};
  EXPECT_EQ(substitute("--law=${law}:${joint}$x", vars).value(), "--law=pid:3$x");
  const auto unknown = substitute("${lawx}", vars);
  ASSERT_FALSE(unknown.has_value());
  EXPECT_EQ(unknown.error().message, "unknown variable 'lawx' in '${lawx}' (known: joint, law)");
  EXPECT_NE(substitute("${law", vars).error().message.find("unclosed"), std::string::npos);
}

TEST(DeriveVariables, LockstepFlagFollowsLockstep) {
  Variables vars{{"lockstep", "false"}};
  derive_variables(vars);
  EXPECT_EQ(vars.at("lockstep_flag"), "");
  vars["lockstep"] = "true";
  derive_variables(vars);
  EXPECT_EQ(vars.at("lockstep_flag"), "--lockstep");
}

}  // namespace
}  // namespace mrac::launch
