#include "mrac/control/tde_ntsm.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "lti_plant.hpp"

namespace mrac::control {
namespace {

TdeNtsmParams hand_params() {
  return {.inertia_v_s2_per_deg = 1e-4,
          .exponent_a = 9,
          .exponent_b = 7,
          .surface_gain_c = 0.5,
          .switching_gain_deg_s2 = 100.0,
          .boundary_layer_deg = 2.0};
}

TEST(SignedPower, KeepsTheSign) {
  EXPECT_DOUBLE_EQ(signed_power(8.0, 1.0 / 3.0), 2.0);
  EXPECT_DOUBLE_EQ(signed_power(-8.0, 1.0 / 3.0), -2.0);
  EXPECT_DOUBLE_EQ(signed_power(0.0, 0.5), 0.0);
}

// Two steps of eq. (18) worked by hand (values from a separate calculation).
TEST(TdeNtsm, MatchesHandComputedSteps) {
  auto law = TdeNtsm::create(hand_params(), 0.01);
  ASSERT_TRUE(law.has_value());

  // e = 0.5, ė = 1: s = 0.5 + 0.5·1 = 1, sat(s/δ) = 0.5, no time-delay term yet:
  // u = 1e-4·(10 + (7/9)/0.5·1 + 100·0.5) = 0.0061555…
  const LawOutput first = law->step({1.0, 2.0}, {1.5, 3.0, 10.0}, 0.01);
  EXPECT_NEAR(first.voltage_v, 0.006155555555555556, 1e-15);
  EXPECT_DOUBLE_EQ(law->sliding_variable(), 1.0);

  // e = 0.51, ė = −0.9, θ̈(k−1) = (4 − 2)/0.01 = 200:
  // s = 0.51 + 0.5·(−0.9^(9/7)) = 0.0733445, time-delay term = 0.0061556 − 1e-4·200.
  const LawOutput second = law->step({1.02, 4.0}, {1.53, 3.1, 10.0}, 0.01);
  EXPECT_NEAR(law->sliding_variable(), 0.07334448969070345, 1e-14);
  EXPECT_NEAR(law->diagnostics().disturbance_estimate, -0.013844444444444444, 1e-15);
  EXPECT_NEAR(second.voltage_v, -0.012622000491309526, 1e-14);
  EXPECT_FALSE(second.saturated);
}

TEST(TdeNtsm, TimeDelayTermUsesTheClampedCommand) {
  TdeNtsmParams p = hand_params();
  p.voltage_limit_v = 0.001;
  auto law = TdeNtsm::create(p, 0.01);
  ASSERT_TRUE(law.has_value());

  const LawOutput first = law->step({0.0, 0.0}, {10.0, 0.0, 0.0}, 0.01);
  ASSERT_TRUE(first.saturated);
  law->step({0.0, 0.0}, {10.0, 0.0, 0.0}, 0.01);

  EXPECT_DOUBLE_EQ(law->diagnostics().disturbance_estimate, 0.001);
}

TEST(TdeNtsm, TracksOnAnLtiJointWithTable1Gains) {
  // Joint 2 of Table 1 on joint 2's nominal model.
  const TdeNtsmParams p{.inertia_v_s2_per_deg = 9.1e-5,
                        .exponent_a = 21,
                        .exponent_b = 19,
                        .surface_gain_c = 0.08,
                        .switching_gain_deg_s2 = 180.0,
                        .boundary_layer_deg = 4.0};
  auto law = TdeNtsm::create(p, 0.01);
  ASSERT_TRUE(law.has_value());
  testing::LtiPlant plant(5015.0, 30.6, 0.01, 0.0035);
  const testing::SineSum trajectory{{{30.0, 0.05}}};
  double worst_late_error = 0.0;

  for (int k = 0; k < 2000; ++k) {
    const SetpointDeg setpoint = trajectory.at(k * 0.01);
    if (k > 500) {
      worst_late_error =
          std::max(worst_late_error, std::abs(setpoint.position_deg - plant.position_deg()));
    }
    plant.advance(law->step(plant.measure(), setpoint, 0.01).voltage_v, 500.0);
  }

  EXPECT_LT(worst_late_error, 0.5);
}

TEST(TdeNtsm, ResetForgetsThePreviousSample) {
  auto law = TdeNtsm::create(hand_params(), 0.01);
  auto fresh = TdeNtsm::create(hand_params(), 0.01);
  ASSERT_TRUE(law.has_value() && fresh.has_value());
  law->step({5.0, 9.0}, {1.0, 0.0, 0.0}, 0.01);

  law->reset();

  EXPECT_DOUBLE_EQ(law->step({1.0, 2.0}, {1.5, 3.0, 10.0}, 0.01).voltage_v,
                   fresh->step({1.0, 2.0}, {1.5, 3.0, 10.0}, 0.01).voltage_v);
}

TEST(TdeNtsm, RejectsExponentsOutsideTheTerminalSlidingRange) {
  TdeNtsmParams even = hand_params();
  even.exponent_a = 8;
  auto law = TdeNtsm::create(even, 0.01);
  ASSERT_FALSE(law.has_value());
  EXPECT_NE(law.error().message.find("exponent_a"), std::string::npos);

  TdeNtsmParams ratio = hand_params();
  ratio.exponent_a = 15;  // a/b > 2
  EXPECT_FALSE(TdeNtsm::create(ratio, 0.01).has_value());

  TdeNtsmParams no_layer = hand_params();
  no_layer.boundary_layer_deg = 0.0;
  EXPECT_FALSE(TdeNtsm::create(no_layer, 0.01).has_value());
}

}  // namespace
}  // namespace mrac::control
