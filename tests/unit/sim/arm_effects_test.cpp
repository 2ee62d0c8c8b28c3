// The plant's non-ideal effects (docs/arm.md): each one off is today's plant bit for bit, each one
// on checked against its closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <vector>

#include "count_allocations.hpp"
#include "golden_scenario.hpp"
#include "mrac/sim/arm.hpp"
#include "reference_arm.hpp"

namespace mrac::sim {
namespace {

JointVector deg(double q1, double q2, double q3, double q4) {
  return JointVector(rad_from_deg(q1), rad_from_deg(q2), rad_from_deg(q3), rad_from_deg(q4));
}

// Frictionless, unpowered (open windings), no hard stops: energy is conserved.
ArmModel conservative_model() {
  ArmModel model = testing::ideal_arm_model();
  for (JointParameters& joint : model.joints) {
    joint.coulomb_friction_nm = 0.0;
    joint.viscous_friction_nm_s_per_rad = 0.0;
    joint.resistance_ohm = std::numeric_limits<double>::infinity();
    joint.min_position_deg = -1e6;
    joint.max_position_deg = 1e6;
  }
  return model;
}

// Links, rotors on their motor sides, springs (beyond the free play) and gravity [J].
double total_energy(const Arm& arm) {
  const ArmModel& model = arm.model();
  double energy_j = arm.dynamics().kinetic_energy(arm.position_rad(), arm.velocity_rad_s()) +
                    arm.dynamics().potential_energy(arm.position_rad());
  for (int j = 0; j < kJointCount; ++j) {
    const JointParameters& joint = model.joints[static_cast<std::size_t>(j)];
    if (joint.joint_stiffness_nm_per_rad == 0.0) {
      continue;
    }
    const double rotor_kg_m2 = joint.gear_ratio * joint.gear_ratio * joint.rotor_inertia_kg_m2;
    const double half_play_rad = 0.5 * rad_from_deg(joint.backlash_deg);
    const double twist_rad = arm.motor_position_rad()(j) - arm.position_rad()(j);
    const double stretch_rad = std::max(std::abs(twist_rad) - half_play_rad, 0.0);
    energy_j += 0.5 * rotor_kg_m2 *
                    (arm.motor_velocity_rad_s()(j) * arm.motor_velocity_rad_s()(j) -
                     arm.velocity_rad_s()(j) * arm.velocity_rad_s()(j)) +
                0.5 * joint.joint_stiffness_nm_per_rad * stretch_rad * stretch_rad;
  }
  return energy_j;
}

TEST(ArmEffects, AllOffIsThePlantOfIssue3BitForBit) {
  // Golden values: the plant at commit edcee59 (before these effects) on deploy/robots/
  // arm4_ideal.yaml running golden_scenario.hpp, printed with %a.
  Arm arm(testing::ideal_arm_model());
  JointVector q;
  JointVector qd;

  const std::uint64_t hash = run_scenario(arm, q, qd);

  EXPECT_EQ(hash, 0x988d410abab996d1ULL);
  EXPECT_EQ(q(0), -0x1.71482e5176b35p-4);
  EXPECT_EQ(qd(0), 0x1.c9c54aa41442ap+1);
  EXPECT_EQ(q(1), 0x1.0c152382d7365p+1);
  EXPECT_EQ(q(2), 0x1.9d3298856cf3dp-1);
  EXPECT_EQ(qd(2), -0x1.656e959ab0498p+1);
  EXPECT_EQ(q(3), -0x1.0c152382d7365p+1);
}

TEST(ArmEffects, NoiseIsDeterministicFromTheSeed) {
  ArmModel model = testing::ideal_arm_model();
  for (JointParameters& joint : model.joints) {
    joint.position_noise_deg = 0.01;
  }
  ArmModel other_seed = model;
  other_seed.seed = model.seed + 1;
  Arm first(model);
  Arm second(model);
  Arm third(other_seed);
  int differences_from_other_seed = 0;

  for (int n = 0; n < 200; ++n) {
    for (int j = 0; j < kJointCount; ++j) {
      ASSERT_EQ(first.encoder_counts(j), second.encoder_counts(j)) << "sample " << n;
      differences_from_other_seed += first.encoder_counts(j) != third.encoder_counts(j) ? 1 : 0;
      first.set_brake(j, true);
      second.set_brake(j, true);
      third.set_brake(j, true);
    }
    first.advance(0.01);
    second.advance(0.01);
    third.advance(0.01);
  }

  EXPECT_GT(differences_from_other_seed, 400);
}

TEST(ArmEffects, NoiseIsGaussianWithTheConfiguredDeviationBeforeQuantisation) {
  ArmModel model = testing::ideal_arm_model();
  model.joints[0].position_noise_deg = 0.05;
  model.joints[0].encoder_resolution_deg = 0.001;
  Arm arm(model);  // joint 1 (yaw) at rest with 0 V stays at rest
  double sum = 0.0;
  double sum_squares = 0.0;
  int beyond_two_sigma = 0;
  constexpr int kSamples = 20000;

  for (int n = 0; n < kSamples; ++n) {
    const double reading_deg = arm.encoder_counts(0) * 0.001;
    sum += reading_deg;
    sum_squares += reading_deg * reading_deg;
    beyond_two_sigma += std::abs(reading_deg) > 0.1 ? 1 : 0;
    arm.advance(0.001);
  }

  const double mean = sum / kSamples;
  const double deviation = std::sqrt(sum_squares / kSamples - mean * mean);
  // Quantisation adds resolution^2/12 to the variance: sqrt(0.05^2 + 0.001^2/12) = 0.050001.
  EXPECT_NEAR(mean, 0.0, 4.0 * 0.05 / std::sqrt(kSamples));
  EXPECT_NEAR(deviation, 0.05, 0.05 * 0.03);
  EXPECT_NEAR(static_cast<double>(beyond_two_sigma) / kSamples, 0.0455, 0.006);  // Gaussian
  EXPECT_EQ(arm.position_rad()(0), 0.0);
}

TEST(ArmEffects, DeadTimeDelaysTheMotorVoltage) {
  ArmModel model = testing::ideal_arm_model();
  model.joints[0].drive_dead_time_s = 0.005;
  Arm arm(model);
  arm.set_command_v(0, 1.0);
  arm.set_command_v(1, 1.0);

  std::vector<double> voltage_v;
  for (int n = 0; n < 8; ++n) {
    arm.advance(0.001);
    voltage_v.push_back(arm.motor_voltage_v()(0));
  }

  // The step that starts at 5 ms is the first to see the command of t = 0.
  for (int n = 0; n < 5; ++n) {
    EXPECT_EQ(voltage_v[static_cast<std::size_t>(n)], 0.0) << "t = " << n + 1 << " ms";
  }
  EXPECT_DOUBLE_EQ(voltage_v[5], 4.8);
  EXPECT_DOUBLE_EQ(arm.motor_voltage_v()(1), 4.8);  // joint 2 has no dead time
}

TEST(ArmEffects, DriveLagIsAFirstOrderStepResponse) {
  ArmModel model = testing::ideal_arm_model();
  model.joints[3].drive_time_constant_s = 0.002;
  Arm arm(model);
  arm.set_command_v(3, -2.0);

  for (int n = 1; n <= 10; ++n) {
    arm.advance(0.001);
    const double t_s = 0.001 * n;
    EXPECT_NEAR(arm.motor_voltage_v()(3), -9.6 * (1.0 - std::exp(-t_s / 0.002)), 1e-12);
  }
}

TEST(ArmEffects, CompliantJointsWithBacklashConserveEnergy) {
  ArmModel model = conservative_model();
  for (JointParameters& joint : model.joints) {
    joint.joint_stiffness_nm_per_rad = 200.0;
    joint.backlash_deg = 0.5;
  }
  Arm arm(model);
  arm.reset_to(deg(10, 25, -40, 30), JointVector(2.0, 0.5, -1.0, 1.5));
  const double initial_j = total_energy(arm);
  double worst_drift_j = 0.0;
  double largest_twist_rad = 0.0;

  for (int cycle = 0; cycle < 2000; ++cycle) {  // 2 s at 1 ms
    arm.advance(0.001);
    worst_drift_j = std::max(worst_drift_j, std::abs(total_energy(arm) - initial_j));
    largest_twist_rad = std::max(
        largest_twist_rad, (arm.motor_position_rad() - arm.position_rad()).cwiseAbs().maxCoeff());
  }

  EXPECT_GT(largest_twist_rad, rad_from_deg(0.5));  // the springs were really stretched
  EXPECT_LT(worst_drift_j, 1e-4 * std::abs(initial_j));
}

TEST(ArmEffects, BacklashTransmitsNothingWithinThePlay) {
  ArmModel model = testing::ideal_arm_model();
  model.joints[0].joint_stiffness_nm_per_rad = 500.0;
  model.joints[0].backlash_deg = 2.0;
  Arm arm(model);
  arm.set_command_v(0, 2.0);

  while (arm.motor_position_rad()(0) < rad_from_deg(0.9) && arm.time_s() < 1.0) {
    arm.advance(0.0005);
  }

  // Yaw at rest with the pitch joints upright: nothing but the spring acts on link 1, and the
  // motor side is still within the 1 deg half play.
  EXPECT_LT(arm.motor_position_rad()(0), rad_from_deg(1.0));
  EXPECT_EQ(arm.position_rad()(0), 0.0);
  EXPECT_EQ(arm.velocity_rad_s()(0), 0.0);
}

TEST(ArmEffects, StaticFrictionHoldsBelowBreakawayAndCreepsAtTheStribeckBalance) {
  ArmModel model = testing::ideal_arm_model();
  JointParameters& joint = model.joints[0];
  joint.coulomb_friction_nm = 0.2;
  joint.static_friction_nm = 0.5;
  joint.stribeck_velocity_deg_s = 2.0;
  const double gain_nm_per_v = model.gear_efficiency * joint.gear_ratio *
                               joint.torque_constant_nm_per_a * model.driver_gain_v_per_v /
                               joint.resistance_ohm;
  const double command_v = 0.35 / gain_nm_per_v;  // stall torque between Coulomb and static
  Arm sticking(model);
  ArmModel coulomb_only = model;
  coulomb_only.joints[0].static_friction_nm = 0.0;
  Arm sliding(coulomb_only);
  sticking.set_command_v(0, command_v);
  sliding.set_command_v(0, command_v);

  for (int n = 0; n < 200; ++n) {
    sticking.advance(0.01);
    sliding.advance(0.01);
  }

  // Steady creep: motor torque(v) = (Fc + (Fs - Fc) exp(-(v/vs)^2)) tanh(v/vt) + b v.
  const double back_emf = joint.torque_constant_nm_per_a * joint.gear_ratio;
  const double torque_per_a =
      model.gear_efficiency * joint.gear_ratio * joint.torque_constant_nm_per_a;
  const auto balance = [&](double v_rad_s) {
    const double drive_nm = torque_per_a *
                            (model.driver_gain_v_per_v * command_v - back_emf * v_rad_s) /
                            joint.resistance_ohm;
    const double ratio = v_rad_s / rad_from_deg(2.0);
    const double friction_nm =
        (0.2 + 0.3 * std::exp(-ratio * ratio)) * std::tanh(v_rad_s / rad_from_deg(0.3)) +
        joint.viscous_friction_nm_s_per_rad * v_rad_s;
    return drive_nm - friction_nm;
  };
  double low = 0.0;
  double high = rad_from_deg(1.0);
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (low + high);
    (balance(mid) > 0.0 ? low : high) = mid;
  }
  EXPECT_NEAR(sticking.velocity_rad_s()(0), low, 1e-6 * low + 1e-9);
  EXPECT_LT(sticking.velocity_rad_s()(0), rad_from_deg(0.3));
  // Coulomb alone breaks away: (0.35 - 0.2) N m over the back-EMF and viscous damping.
  EXPECT_GT(sliding.velocity_rad_s()(0), rad_from_deg(1.0));
}

TEST(ArmEffects, EveryEffectOnStillAllocatesNothing) {
  ArmModel model = testing::ideal_arm_model();
  for (JointParameters& joint : model.joints) {
    joint.position_noise_deg = 0.002;
    joint.drive_time_constant_s = 0.002;
    joint.drive_dead_time_s = 0.004;
    joint.joint_stiffness_nm_per_rad = 300.0;
    joint.joint_damping_nm_s_per_rad = 0.5;
    joint.backlash_deg = 0.05;
    joint.static_friction_nm = 1.5 * joint.coulomb_friction_nm;
  }
  Arm arm(model);
  const long before = counted_allocations();
  for (int cycle = 0; cycle < 200; ++cycle) {
    arm.set_command_v(cycle % kJointCount, cycle % 7 == 0 ? -1.0 : 1.0);
    arm.advance(0.001);
    (void)arm.current_a();
    (void)arm.encoder_counts(cycle % kJointCount);
  }

  EXPECT_EQ(counted_allocations() - before, 0);
  EXPECT_TRUE(arm.position_rad().allFinite());
}

}  // namespace
}  // namespace mrac::sim
