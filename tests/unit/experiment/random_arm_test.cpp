// The Monte-Carlo's random arms (docs/experiment.md): every factor inside the documented range, the draw a
// function of (seed, index) alone, the payload step on every other arm, and apply_draw()
// scaling the calibrated arm's values by exactly the drawn factors.
#include "random_arm.hpp"

#include <gtest/gtest.h>

#include "mrac/config/arm_config.hpp"

namespace mrac::experiment {
namespace {

TEST(RandomArm, EveryFactorLiesInTheIssuesRange) {
  for (int index = 0; index < 200; ++index) {
    const ArmDraw draw = draw_arm(3, index);

    for (std::size_t j = 0; j < kJointCount; ++j) {
      EXPECT_GE(draw.link_inertia_scale[j], 0.5);
      EXPECT_LE(draw.link_inertia_scale[j], 2.0);
      EXPECT_GE(draw.link_mass_scale[j], j == 0 ? 1.0 : 0.5);
      EXPECT_LE(draw.link_mass_scale[j], j == 0 ? 1.0 : 2.0);
      EXPECT_GE(draw.friction_scale[j], 0.5);
      EXPECT_LE(draw.friction_scale[j], 3.0);
      EXPECT_GE(draw.motor_gain_scale[j], 0.6);
      EXPECT_LE(draw.motor_gain_scale[j], 1.5);
      EXPECT_GE(draw.lag_scale[j], 0.5);
      EXPECT_LE(draw.lag_scale[j], 2.0);
      EXPECT_GE(draw.dead_time_scale[j], 0.5);
      EXPECT_LE(draw.dead_time_scale[j], 2.0);
      EXPECT_GE(draw.noise_deg[j], 0.0);
      EXPECT_LE(draw.noise_deg[j], 0.1);
    }
    EXPECT_GE(draw.payload_kg, 0.0);
    EXPECT_LE(draw.payload_kg, 1.0);
    EXPECT_EQ(draw.payload_step, index % 2 == 1);
  }
}

TEST(RandomArm, ADrawDependsOnSeedAndIndexOnly) {
  const ArmDraw a = draw_arm(1, 7);
  const ArmDraw b = draw_arm(1, 7);
  const ArmDraw other_index = draw_arm(1, 8);
  const ArmDraw other_seed = draw_arm(2, 7);

  EXPECT_EQ(a.motor_gain_scale, b.motor_gain_scale);
  EXPECT_EQ(a.noise_seed, b.noise_seed);
  EXPECT_NE(a.motor_gain_scale, other_index.motor_gain_scale);
  EXPECT_NE(a.motor_gain_scale, other_seed.motor_gain_scale);
}

TEST(RandomArm, ApplyDrawScalesTheCalibratedArm) {
  auto base = config::load_arm_model_file(std::string(MRAC_SOURCE_DIR) +
                                          "/deploy/robots/arm4.yaml");
  ASSERT_TRUE(base.has_value()) << base.error().message;
  const ArmDraw draw = draw_arm(1, 3);

  const sim::ArmModel arm = apply_draw(*base, draw);

  EXPECT_DOUBLE_EQ(arm.links[0].mass_kg, base->links[0].mass_kg * draw.link_mass_scale[1]);
  EXPECT_DOUBLE_EQ(arm.links[2].inertia_y_kg_m2,
                   base->links[2].inertia_y_kg_m2 * draw.link_inertia_scale[3]);
  EXPECT_DOUBLE_EQ(arm.turret_inertia_kg_m2,
                   base->turret_inertia_kg_m2 * draw.link_inertia_scale[0]);
  EXPECT_DOUBLE_EQ(arm.joints[3].torque_constant_nm_per_a,
                   base->joints[3].torque_constant_nm_per_a * draw.motor_gain_scale[3]);
  EXPECT_DOUBLE_EQ(arm.joints[1].static_friction_nm,
                   base->joints[1].static_friction_nm * draw.friction_scale[1]);
  EXPECT_DOUBLE_EQ(arm.joints[2].drive_dead_time_s,
                   base->joints[2].drive_dead_time_s * draw.dead_time_scale[2]);
  EXPECT_DOUBLE_EQ(arm.joints[0].position_noise_deg, draw.noise_deg[0]);
  EXPECT_DOUBLE_EQ(arm.payload_kg, draw.payload_kg);
  EXPECT_EQ(arm.seed, draw.noise_seed);
}

}  // namespace
}  // namespace mrac::experiment
