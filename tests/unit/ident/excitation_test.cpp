#include "mrac/ident/excitation.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "mrac/ident/joint_commissioner.hpp"

namespace mrac::ident {
namespace {

constexpr double kPeriod_s = 0.01;

/// θ̈ = −a·θ̇ + K·u, integrated finely: a joint for the generator to drive.
struct LinearJoint {
  double gain_deg_s2_per_v = 5000.0;
  double damping_per_s = 40.0;
  double position_deg = 0.0;
  double velocity_deg_s = 0.0;
  void advance(double voltage_v) {
    constexpr int kSteps = 50;
    const double h = kPeriod_s / kSteps;
    for (int k = 0; k < kSteps; ++k) {
      velocity_deg_s += h * (-damping_per_s * velocity_deg_s + gain_deg_s2_per_v * voltage_v);
      position_deg += h * velocity_deg_s;
    }
  }
};

TEST(ExcitationTest, ValidateNamesTheBadField) {
  ExcitationParams params;
  params.bounds.voltage_limit_v = -1.0;
  auto ok = validate(params);
  ASSERT_FALSE(ok.has_value());
  EXPECT_NE(ok.error().message.find("voltage_limit_v"), std::string::npos);
  params = {};
  params.max_hold_s = 0.001;  // below min_hold_s
  ok = validate(params);
  ASSERT_FALSE(ok.has_value());
  EXPECT_NE(ok.error().message.find("max_hold_s"), std::string::npos);
  EXPECT_TRUE(validate(ExcitationParams{}).has_value());
}

TEST(ExcitationTest, StaysWithinItsBoundsAndGrowsItsAmplitude) {
  ExcitationParams params;
  params.duration_s = 20.0;
  ExcitationGenerator generator(params);
  LinearJoint joint;
  for (int n = 0; n < 2000; ++n) {
    const ExcitationOutput out = generator.step(n * kPeriod_s, joint.position_deg);
    ASSERT_FALSE(is_abort(out.status)) << "t = " << n * kPeriod_s << ": " << to_string(out.status);
    ASSERT_LE(std::abs(out.voltage_v), params.bounds.voltage_limit_v);
    joint.advance(out.voltage_v);
  }
  const ExcitationSummary& s = generator.summary();
  EXPECT_GT(s.final_amplitude_v,
            5.0 * params.initial_amplitude_fraction * params.bounds.voltage_limit_v);
  EXPECT_LT(s.peak_excursion_deg, params.bounds.position_window_deg);
  EXPECT_LT(s.peak_velocity_deg_s, params.bounds.max_velocity_deg_s);
  EXPECT_GT(s.peak_excursion_deg, 0.2 * params.bounds.position_window_deg);
}

TEST(ExcitationTest, ReportsAWindowThatWouldBeCrossedWithZeroCommand) {
  ExcitationParams params;
  ExcitationGenerator generator(params);
  ExcitationOutput out = generator.step(0.0, 30.0);  // the start pose
  // A joint sliding away at 40°/s: at 9.5° out, the prediction 9.5 + 40·0.05 crosses 10°.
  double position_deg = 30.0;
  int n = 1;
  for (; n < 100 && !is_abort(out.status); ++n) {
    position_deg += 0.4;
    out = generator.step(n * kPeriod_s, position_deg);
  }
  EXPECT_EQ(out.status, ExcitationStatus::kWindowWouldBeCrossed);
  EXPECT_EQ(out.voltage_v, 0.0);
  EXPECT_LT(position_deg - 30.0, params.bounds.position_window_deg);
}

TEST(ExcitationTest, ReportsTheVelocityLimit) {
  ExcitationParams params;
  params.bounds.position_window_deg = 90.0;
  params.bounds.max_velocity_deg_s = 20.0;
  ExcitationGenerator generator(params);
  ExcitationOutput out = generator.step(0.0, 0.0);
  for (int n = 1; n < 100 && !is_abort(out.status); ++n) {
    out = generator.step(n * kPeriod_s, 0.5 * n);  // 50°/s
  }
  EXPECT_EQ(out.status, ExcitationStatus::kVelocityLimitCrossed);
  EXPECT_EQ(out.voltage_v, 0.0);
}

TEST(ExcitationTest, HoldsOutsideItsWindowAndCommandsWholeMillivolts) {
  JointCommissioningParams params;
  params.excitation.start_s = 1.0;
  params.excitation.duration_s = 2.0;
  auto commissioner = JointCommissioner::create(2, params);
  ASSERT_TRUE(commissioner.has_value()) << commissioner.error().message;
  LinearJoint joint;
  for (int n = 0; n < 400; ++n) {
    const double t_s = n * kPeriod_s;
    const ExcitationOutput out = commissioner->step(t_s, joint.position_deg);
    const bool inside = t_s >= 1.0 && t_s < 3.0;
    EXPECT_EQ(out.status, inside ? ExcitationStatus::kExciting : ExcitationStatus::kHolding);
    EXPECT_DOUBLE_EQ(out.voltage_v, std::round(out.voltage_v * 1000.0) / 1000.0);
    joint.advance(out.voltage_v);
  }
  EXPECT_EQ(commissioner->recorded(), 200U);
  EXPECT_TRUE(commissioner->finished(3.0));
}

}  // namespace
}  // namespace mrac::ident
