// The Monte-Carlo's feasibility check (services/experiment/montecarlo_feasibility.cpp): the
// static gravity load against a hand calculation from arm4.yaml, the dynamic load reducing to it
// on a very slow trajectory, the back-EMF limit, and the simulator itself holding a joint at the
// trajectory's peak with full voltage when the check says it can and not when it says it cannot.
#include "montecarlo_feasibility.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "mrac/config/arm_config.hpp"
#include "mrac/sim/arm.hpp"

namespace mrac::experiment {
namespace {

sim::ArmModel calibrated_arm() {
  auto arm = config::load_arm_model_file(std::string(MRAC_SOURCE_DIR) + "/deploy/robots/arm4.yaml");
  EXPECT_TRUE(arm.has_value()) << arm.error().message;
  return *arm;
}

TEST(MonteCarloFeasibility, StaticGravityLoadOfJoint4MatchesAHandCalculation) {
  const sim::ArmModel arm = calibrated_arm();

  const JointValues load = static_gravity_load(arm, 0.5, SineTrajectory{});

  // Every joint at +30°: link 4 lies horizontal. Gravity: g·(0.20 kg·0.040 m + 0.5 kg·0.12 m);
  // the stalled motor: 0.70·33·0.02896 N m/A·min(1.94 A, 24 V/3.314 Ω).
  const double gravity_nm = 9.80665 * (0.20 * 0.040 + 0.5 * 0.12);
  const double available_nm = 0.70 * 33.0 * 0.02896 * 1.94;
  EXPECT_NEAR(load[3], gravity_nm / available_nm, 1e-6);
  EXPECT_NEAR(load[0], 0.0, 1e-12);  // yaw: no gravity
}

TEST(MonteCarloFeasibility, AVerySlowTrajectoryNeedsTheStaticTorque) {
  const sim::ArmModel arm = calibrated_arm();

  const JointValues slow = torque_load(arm, 0.5, SineTrajectory{.period_s = 1e5});
  const JointValues at_rest = static_gravity_load(arm, 0.5, SineTrajectory{});

  for (std::size_t j = 1; j < kJointCount; ++j) {
    EXPECT_NEAR(slow[j], at_rest[j], 1e-3 * at_rest[j]) << "joint " << j + 1;
  }
}

TEST(MonteCarloFeasibility, TheCalibratedArmIsFeasibleAndATooFastTrajectoryIsNot) {
  const sim::ArmModel arm = calibrated_arm();

  const JointValues paper = torque_load(arm, 0.0, SineTrajectory{.period_s = 10.0});
  // 30°·2π/0.05 s = 65 rad/s at joint 4: a back-EMF of 0.02896·33·65 = 62 V > 24 V.
  const JointValues too_fast = torque_load(arm, 0.0, SineTrajectory{.period_s = 0.05});

  for (std::size_t j = 0; j < kJointCount; ++j) {
    EXPECT_LT(paper[j], 1.0) << "joint " << j + 1;
  }
  EXPECT_TRUE(std::isinf(too_fast[3]));
}

// Joint 4 (made rigid, so that no spring rings) held at +30° with the others braked, the full
// command against gravity for 0.3 s: the load 0.9 arm rises, the load 1.1 arm falls.
double joint4_rise_rad(double load) {
  sim::ArmModel arm = calibrated_arm();
  const double per_kg = static_gravity_load(arm, 1.0, SineTrajectory{})[3] -
                        static_gravity_load(arm, 0.0, SineTrajectory{})[3];
  const double payload_kg = (load - static_gravity_load(arm, 0.0, SineTrajectory{})[3]) / per_kg;
  EXPECT_NEAR(static_gravity_load(arm, payload_kg, SineTrajectory{})[3], load, 1e-9);
  for (sim::JointParameters& joint : arm.joints) {
    joint.initial_position_deg = 30.0;
    joint.position_noise_deg = 0.0;
  }
  arm.joints[3].joint_stiffness_nm_per_rad = 0.0;
  arm.payload_kg = payload_kg;
  sim::Arm plant(arm);
  for (int j = 0; j < 3; ++j) {
    plant.set_brake(j, true);
  }
  const double start_rad = plant.position_rad()(3);
  // Gravity pulls a raised upright arm further out (towards +q): hold it with −5 V.
  plant.set_command_v(3, -5.0);
  for (int k = 0; k < 30; ++k) {
    plant.advance(0.01);
  }
  return start_rad - plant.position_rad()(3);
}

TEST(MonteCarloFeasibility, TheSimulatorHoldsJoint4ExactlyWhenTheCheckSaysItCan) {
  EXPECT_GT(joint4_rise_rad(0.9), 0.0);
  EXPECT_LT(joint4_rise_rad(1.1), 0.0);
}

}  // namespace
}  // namespace mrac::experiment
