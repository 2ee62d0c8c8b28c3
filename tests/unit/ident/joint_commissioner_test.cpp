// JointCommissioner against a known linear plant: the record must hold the input the plant
// really got. Live, the gateway substitutes the previous command for a late one and the next
// JointState reports what was applied (correct_last_voltage()).
#include "mrac/ident/joint_commissioner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace mrac::ident {
namespace {

constexpr double kPeriod_s = 0.01;
constexpr double kGain = 5000.0;   // deg/s²/V
constexpr double kDamping = 40.0;  // 1/s

/// θ̈ = −a·θ̇ + K·u over one period, 100 Euler substeps.
void advance(double& position_deg, double& velocity_deg_s, double voltage_v) {
  constexpr int kSubsteps = 100;
  const double h = kPeriod_s / kSubsteps;
  for (int k = 0; k < kSubsteps; ++k) {
    velocity_deg_s += h * (-kDamping * velocity_deg_s + kGain * voltage_v);
    position_deg += h * velocity_deg_s;
  }
}

/// Commissions the plant for 20 s; every 5th command is late and the plant keeps the previous
/// one instead. `report_applied`: the applied voltage is passed back after each step.
Result<JointModel> commission(bool report_applied) {
  JointCommissioningParams params;
  params.excitation.duration_s = 20.0;
  params.estimator.period_s = kPeriod_s;
  auto commissioner = JointCommissioner::create(2, params);
  EXPECT_TRUE(commissioner.has_value());
  double position_deg = 0.0, velocity_deg_s = 0.0, applied_v = 0.0;
  for (int n = 0; n * kPeriod_s < params.excitation.duration_s; ++n) {
    if (report_applied) {
      commissioner->correct_last_voltage(applied_v);
    }
    const ExcitationOutput out = commissioner->step(n * kPeriod_s, position_deg);
    EXPECT_FALSE(is_abort(out.status)) << to_string(out.status);
    if (n % 5 != 4) {  // on time; else the late command is replaced by the previous one
      applied_v = out.voltage_v;
    }
    advance(position_deg, velocity_deg_s, applied_v);
  }
  return commissioner->estimate();
}

TEST(JointCommissionerTest, FitsTheVoltageTheDriveAppliedNotTheLateCommand) {
  auto corrected = commission(true);
  ASSERT_TRUE(corrected.has_value()) << corrected.error().message;
  // The Euler integration of the truth is the only model error.
  EXPECT_NEAR(corrected->model.gain_deg_s2_per_v.value / kGain, 1.0, 0.02);
  EXPECT_NEAR(corrected->model.damping_per_s.value / kDamping, 1.0, 0.02);

  // The same run fitted on the commands it sent: a fifth of them never reached the plant.
  auto uncorrected = commission(false);
  const double gain = uncorrected ? uncorrected->model.gain_deg_s2_per_v.value : 0.0;
  std::printf("K corrected %.1f, uncorrected %.1f (true %.1f)\n",
              corrected->model.gain_deg_s2_per_v.value, gain, kGain);
  EXPECT_GT(std::abs(gain / kGain - 1.0), 0.05) << "the late commands should have biased the fit";
}

}  // namespace
}  // namespace mrac::ident
