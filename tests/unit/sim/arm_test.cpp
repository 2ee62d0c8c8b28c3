#include "mrac/sim/arm.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>

#include "count_allocations.hpp"
#include "mrac/sim/linearised_joint_model.hpp"
#include "reference_arm.hpp"

namespace mrac::sim {
namespace {

JointVector deg(double q1, double q2, double q3, double q4) {
  return JointVector(rad_from_deg(q1), rad_from_deg(q2), rad_from_deg(q3), rad_from_deg(q4));
}

// No friction, windings open-circuited (no motor torque, no back-EMF), hard stops far away.
ArmModel conservative_model() {
  ArmModel model = testing::reference_arm_model();
  for (JointParameters& joint : model.joints) {
    joint.coulomb_friction_nm = 0.0;
    joint.viscous_friction_nm_s_per_rad = 0.0;
    joint.resistance_ohm = std::numeric_limits<double>::infinity();
    joint.min_position_deg = -1e6;
    joint.max_position_deg = 1e6;
  }
  return model;
}

double total_energy(const Arm& arm) {
  return arm.dynamics().kinetic_energy(arm.position_rad(), arm.velocity_rad_s()) +
         arm.dynamics().potential_energy(arm.position_rad());
}

TEST(Arm, ConservesEnergyWithoutFrictionOrInput) {
  Arm arm(conservative_model());
  arm.set_payload_kg(0.2);
  arm.reset_to(deg(10, 25, -40, 30), JointVector(2.0, 0.5, -1.0, 1.5));
  const double initial_j = total_energy(arm);
  double worst_drift_j = 0.0;
  double travel_rad = 0.0;

  for (int cycle = 0; cycle < 500; ++cycle) {  // 5 s at 10 ms
    const double before = arm.position_rad()(1);
    arm.advance(0.01);
    travel_rad += std::abs(arm.position_rad()(1) - before);
    worst_drift_j = std::max(worst_drift_j, std::abs(total_energy(arm) - initial_j));
  }

  // The arm really swung around; RK4 at 0.5 ms drifted 3.5e-9 J of 4.7 J when measured.
  EXPECT_GT(travel_rad, 5.0);
  EXPECT_LT(worst_drift_j, 1e-8 * std::abs(initial_j));
}

TEST(Arm, EncoderCountsAreQuantisedToTheResolution) {
  Arm arm(testing::reference_arm_model());
  // Resolutions 0.03, 0.0035, 0.0035, 0.0055 deg: 1.0 / 0.03 = 33.3, 0.01 / 0.0035 = 2.86,
  // -0.01 / 0.0035 = -2.86, 0.00274 / 0.0055 = 0.498.
  arm.reset_to(deg(1.0, 0.01, -0.01, 0.00274));

  EXPECT_EQ(arm.encoder_counts(0), 33);
  EXPECT_EQ(arm.encoder_counts(1), 3);
  EXPECT_EQ(arm.encoder_counts(2), -3);
  EXPECT_EQ(arm.encoder_counts(3), 0);
}

TEST(Arm, EncoderErrorIsAtMostHalfACount) {
  const ArmModel model = testing::reference_arm_model();
  Arm arm(model);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle_deg(-100.0, 100.0);
  for (int trial = 0; trial < 1000; ++trial) {
    const JointVector q = deg(angle_deg(rng), angle_deg(rng), angle_deg(rng), angle_deg(rng));
    arm.reset_to(q);
    for (int j = 0; j < kJointCount; ++j) {
      const double resolution = model.joints[static_cast<std::size_t>(j)].encoder_resolution_deg;
      const double measured_deg = arm.encoder_counts(j) * resolution;
      EXPECT_LE(std::abs(measured_deg - deg_from_rad(q(j))), 0.5 * resolution + 1e-9);
    }
  }
}

TEST(Arm, PositiveCommandMovesEachJointPositively) {
  for (int j = 0; j < kJointCount; ++j) {
    Arm arm(testing::reference_arm_model());
    // Leaning backwards, gravity pulls every pitch joint negative: positive motion is the
    // motor's doing. The other joints are held by their brakes.
    arm.reset_to(deg(0, -20, -10, -10));
    for (int other = 0; other < kJointCount; ++other) {
      arm.set_brake(other, other != j);
    }
    EXPECT_GE(arm.dynamics().gravity_torque(arm.position_rad())(j), 0.0);
    const std::int32_t start_counts = arm.encoder_counts(j);
    arm.set_command_v(j, 2.0);

    arm.advance(0.05);

    EXPECT_GT(arm.velocity_rad_s()(j), 0.0) << "joint " << j + 1;
    EXPECT_GT(arm.encoder_counts(j), start_counts) << "joint " << j + 1;
  }
}

TEST(Arm, CommandIsClampedToTheDriveRange) {
  Arm arm(testing::reference_arm_model());
  arm.set_command_v(3, 100.0);
  const double clamped = arm.current_a()(3);
  arm.set_command_v(3, 5.0);

  EXPECT_DOUBLE_EQ(arm.current_a()(3), clamped);
}

TEST(Arm, CurrentLimitIsRespected) {
  const ArmModel model = testing::reference_arm_model();
  Arm arm(model);
  arm.set_command_v(1, 5.0);  // 24 V across 0.70 ohm would be 34 A at rest

  EXPECT_DOUBLE_EQ(arm.current_a()(1), model.joints[1].current_limit_a);
  double worst_a = 0.0;
  for (int cycle = 0; cycle < 100; ++cycle) {
    arm.advance(0.001);
    worst_a = std::max(worst_a, arm.current_a().cwiseAbs().maxCoeff());
    for (int j = 0; j < kJointCount; ++j) {
      EXPECT_LE(std::abs(arm.current_a()(j)),
                model.joints[static_cast<std::size_t>(j)].current_limit_a);
    }
  }
  EXPECT_GT(worst_a, 0.0);
}

TEST(Arm, BrakesHoldTheArmAgainstGravityWithZeroInput) {
  Arm arm(testing::reference_arm_model());
  arm.set_payload_kg(0.5);
  arm.reset_to(deg(30, 90, 0, 0));  // horizontal: the largest gravity torques
  std::array<std::int32_t, kJointCount> start_counts{};
  for (int j = 0; j < kJointCount; ++j) {
    arm.set_brake(j, true);
    start_counts[static_cast<std::size_t>(j)] = arm.encoder_counts(j);
  }

  arm.advance(2.0);

  for (int j = 0; j < kJointCount; ++j) {
    EXPECT_TRUE(arm.brake_holding(j)) << "joint " << j + 1;
    EXPECT_EQ(arm.encoder_counts(j), start_counts[static_cast<std::size_t>(j)]);
    EXPECT_EQ(arm.velocity_rad_s()(j), 0.0);
  }
}

TEST(Arm, WeakBrakeSlipsButSlowsTheFall) {
  ArmModel weak = testing::reference_arm_model();
  weak.joints[1].brake_torque_nm = 1.0;  // below the 2.3 N m that joint 2 needs horizontally
  Arm braked(weak);
  Arm free(weak);
  for (Arm* arm : {&braked, &free}) {
    arm->reset_to(deg(0, 90, 0, 0));
    arm->set_brake(0, true);
    arm->set_brake(2, true);
    arm->set_brake(3, true);
  }
  braked.set_brake(1, true);

  braked.advance(0.05);
  free.advance(0.05);

  EXPECT_FALSE(braked.brake_holding(1));
  const double braked_fall = braked.position_rad()(1) - rad_from_deg(90);
  const double free_fall = free.position_rad()(1) - rad_from_deg(90);
  EXPECT_GT(braked_fall, 1e-4);  // gravity pulls a forward-leaning arm further forward
  EXPECT_LT(braked_fall, 0.8 * free_fall);
}

TEST(Arm, SlippingBrakeHoldsAgainOnceTheLoadFallsBelowItsRating) {
  Arm arm(testing::reference_arm_model());
  arm.reset_to(deg(0, 0, 0, 0), JointVector(0.0, 0.5, 0.0, 0.0));
  arm.set_brake(1, true);  // engaged while moving: it slips, then stops the joint

  arm.advance(0.2);

  EXPECT_TRUE(arm.brake_holding(1));
  EXPECT_EQ(arm.velocity_rad_s()(1), 0.0);
  EXPECT_GT(arm.position_rad()(1), 0.0);
}

TEST(Arm, HardStopsBoundThePosition) {
  const ArmModel model = testing::reference_arm_model();
  Arm arm(model);
  arm.set_command_v(0, 5.0);

  arm.advance(3.0);

  EXPECT_DOUBLE_EQ(arm.position_rad()(0), rad_from_deg(model.joints[0].max_position_deg));
}

TEST(Arm, PayloadStepChangesTheGravityTorque) {
  Arm arm(testing::reference_arm_model());
  const JointVector horizontal = deg(0, 90, 0, 0);
  const JointVector before = arm.dynamics().gravity_torque(horizontal);

  arm.set_payload_kg(0.5);

  EXPECT_DOUBLE_EQ(arm.payload_kg(), 0.5);
  EXPECT_NEAR(arm.dynamics().gravity_torque(horizontal)(1) - before(1),
              -kGravity_m_s2 * 0.5 * (0.20 + 0.18 + 0.12), 1e-12);
}

TEST(Arm, AdvanceKeepsTimeAndAllocatesNothing) {
  Arm arm(testing::reference_arm_model());
  arm.set_brake(2, true);
  const long before = counted_allocations();
  for (int cycle = 0; cycle < 100; ++cycle) {
    arm.set_command_v(cycle % kJointCount, 1.0);
    arm.set_payload_kg(cycle < 50 ? 0.0 : 0.5);
    arm.advance(0.01);
    (void)arm.current_a();
    (void)arm.encoder_counts(cycle % kJointCount);
  }

  EXPECT_EQ(counted_allocations() - before, 0);
  EXPECT_NEAR(arm.time_s(), 1.0, 1e-9);
}

TEST(LinearisedJointModel, MatchesHandCalculationForJointOneUpright) {
  // Upright, joint 1 carries the turret, its reflected rotor and the links' long-axis inertias.
  const ArmModel model = testing::reference_arm_model();
  const double inertia = 0.040 + 53.0 * 53.0 * 1.34e-5 + (4.0e-4 + 2.0e-4 + 1.0e-4);
  const double torque_per_a = 0.70 * 53.0 * 0.0603;
  const double gain_deg = kDegPerRad * torque_per_a * 4.8 / (1.16 * inertia);
  const double damping = (torque_per_a * 0.0603 * 53.0 / 1.16 + 0.10) / inertia;

  const LinearisedJointModel nominal = linearised_joint_model(model, 0, JointVector::Zero());

  EXPECT_NEAR(nominal.gain_deg_s2_per_v, gain_deg, 1e-9 * gain_deg);
  EXPECT_NEAR(nominal.damping_per_s, damping, 1e-9 * damping);
}

TEST(LinearisedJointModel, GravityStiffnessMatchesHandCalculationForJointFourUpright) {
  // Joint 4 upright: G4 = -g m4 c4 sin(q4), so g_s = g m4 c4 / M44 with
  // M44 = m4 c4^2 + Iy4 + N^2 Jm = 0.2 * 0.04^2 + 3.0e-4 + 33^2 * 1.03e-6.
  const ArmModel model = testing::reference_arm_model();
  const double inertia = 0.2 * 0.04 * 0.04 + 3.0e-4 + 33.0 * 33.0 * 1.03e-6;
  const double stiffness = model.gravity_m_s2 * 0.2 * 0.04 / inertia;  // 45.05 /s^2

  const LinearisedJointModel nominal = linearised_joint_model(model, 3, JointVector::Zero());
  const LinearisedJointModel yaw = linearised_joint_model(model, 0, JointVector::Zero());

  EXPECT_NEAR(nominal.gravity_stiffness_per_s2, stiffness, 1e-6 * stiffness);
  EXPECT_NEAR(yaw.gravity_stiffness_per_s2, 0.0, 1e-12);
}

TEST(LinearisedJointModel, PredictsJointOneWhereThePlantIsLinear) {
  // Upright and without Coulomb friction, joint 1 is exactly theta'' = -a theta' + K u.
  ArmModel model = testing::reference_arm_model();
  model.joints[0].coulomb_friction_nm = 0.0;
  const LinearisedJointModel nominal = linearised_joint_model(model, 0, JointVector::Zero());
  Arm arm(model);
  constexpr double kCommand_v = 0.2;  // well inside the current limit
  constexpr double kT_s = 0.05;
  arm.set_command_v(0, kCommand_v);

  arm.advance(kT_s);

  const double k = nominal.gain_deg_s2_per_v;
  const double a = nominal.damping_per_s;
  const double velocity_deg_s = k * kCommand_v / a * (1.0 - std::exp(-a * kT_s));
  EXPECT_NEAR(deg_from_rad(arm.velocity_rad_s()(0)), velocity_deg_s, 1e-6 * velocity_deg_s);
}

}  // namespace
}  // namespace mrac::sim
