// Ziegler–Nichols' closed-loop experiment on the simulated arm.
#include "mrac/experiment/zn_tuning.hpp"

#include <gtest/gtest.h>

#include "mrac/config/arm_config.hpp"

namespace mrac::experiment {
namespace {

sim::ArmModel arm() {
  auto model = config::load_arm_model_file(std::string(MRAC_SOURCE_DIR) + "/deploy/robots/arm4.yaml");
  EXPECT_TRUE(model.has_value());
  return *model;
}

TEST(ZnTuning, LowGainDecaysAndHighGainGrows) {
  const auto model = arm();
  OscillationTest test;
  EXPECT_LT(measure_oscillation(model, 0, 0.5, test).amplitude_deg, 0.25 * test.step_deg);
  EXPECT_GT(measure_oscillation(model, 0, 20.0, test).amplitude_deg, 0.25 * test.step_deg);
}

TEST(ZnTuning, UltimateGainSitsAtTheStabilityLimit) {
  const auto model = arm();
  OscillationTest test;
  test.bisection_steps = 20;
  const auto ult = find_ultimate_gain(model, 0, test);
  ASSERT_TRUE(ult.found);
  EXPECT_GT(ult.tu_s, 2 * test.control_period_s);  // a sampled loop oscillates over >= 2 periods
  // Below Ku the oscillation decays to quantisation noise; above it, it is sustained.
  const auto below = measure_oscillation(model, 0, 0.8 * ult.ku_v_per_deg, test);
  const auto above = measure_oscillation(model, 0, 1.25 * ult.ku_v_per_deg, test);
  EXPECT_LT(below.amplitude_deg, 0.25 * test.step_deg);
  EXPECT_GT(above.amplitude_deg, 0.25 * test.step_deg);
  const auto gains = control::ziegler_nichols(ult.ku_v_per_deg, ult.tu_s);
  EXPECT_DOUBLE_EQ(gains.kp_v_per_deg, 0.6 * ult.ku_v_per_deg);
}

}  // namespace
}  // namespace mrac::experiment
