#include "mrac/sim/arm_dynamics.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <random>

#include "reference_arm.hpp"

namespace mrac::sim {
namespace {

constexpr double kG = kGravity_m_s2;

JointVector random_pose(std::mt19937& rng) {
  std::uniform_real_distribution<double> angle(-2.0, 2.0);
  return JointVector(angle(rng), angle(rng), angle(rng), angle(rng));
}

JointVector random_velocity(std::mt19937& rng) {
  std::uniform_real_distribution<double> rate(-3.0, 3.0);
  return JointVector(rate(rng), rate(rng), rate(rng), rate(rng));
}

JointVector deg(double q1, double q2, double q3, double q4) {
  return JointVector(rad_from_deg(q1), rad_from_deg(q2), rad_from_deg(q3), rad_from_deg(q4));
}

// Independent 3D kinematics: link a's frame is Rz(q1) Ry(phi_a), its centre of mass at
// com_a along its z axis from its proximal joint.
struct Bodies {
  std::array<Eigen::Vector3d, kLinkCount> com_m;
  std::array<Eigen::Matrix3d, kLinkCount> rotation;
  Eigen::Vector3d tool_m;
};

Bodies forward_kinematics(const ArmModel& model, const JointVector& q) {
  Bodies bodies;
  const Eigen::Matrix3d yaw = Eigen::AngleAxisd(q(0), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Eigen::Vector3d joint_m(0.0, 0.0, model.shoulder_height_m);
  double phi = 0.0;
  for (std::size_t a = 0; a < kLinkCount; ++a) {
    phi += q(static_cast<Eigen::Index>(a) + 1);
    const Eigen::Matrix3d r = yaw * Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitY());
    bodies.rotation[a] = r;
    bodies.com_m[a] = joint_m + r * Eigen::Vector3d(0.0, 0.0, model.links[a].com_m);
    joint_m += r * Eigen::Vector3d(0.0, 0.0, model.links[a].length_m);
  }
  bodies.tool_m = joint_m;
  return bodies;
}

double kinetic_energy_3d(const ArmModel& model, double payload_kg, const JointVector& q,
                         const JointVector& qd) {
  constexpr double kDt = 1e-6;
  const Bodies ahead = forward_kinematics(model, q + kDt * qd);
  const Bodies behind = forward_kinematics(model, q - kDt * qd);
  const Bodies now = forward_kinematics(model, q);
  double energy = 0.5 * model.turret_inertia_kg_m2 * qd(0) * qd(0);
  for (int j = 0; j < kJointCount; ++j) {
    const JointParameters& joint = model.joints[static_cast<std::size_t>(j)];
    energy += 0.5 * joint.gear_ratio * joint.gear_ratio * joint.rotor_inertia_kg_m2 * qd(j) * qd(j);
  }
  double phid = 0.0;
  for (std::size_t a = 0; a < kLinkCount; ++a) {
    const LinkParameters& link = model.links[a];
    phid += qd(static_cast<Eigen::Index>(a) + 1);
    const Eigen::Vector3d velocity = (ahead.com_m[a] - behind.com_m[a]) / (2.0 * kDt);
    const Eigen::Vector3d pitch_axis =
        Eigen::AngleAxisd(q(0), Eigen::Vector3d::UnitZ()) * Eigen::Vector3d::UnitY();
    const Eigen::Vector3d omega = qd(0) * Eigen::Vector3d::UnitZ() + phid * pitch_axis;
    const Eigen::Vector3d body_omega = now.rotation[a].transpose() * omega;
    const Eigen::Vector3d inertia(link.inertia_x_kg_m2, link.inertia_y_kg_m2, link.inertia_z_kg_m2);
    energy += 0.5 * link.mass_kg * velocity.squaredNorm() +
              0.5 * body_omega.dot(inertia.cwiseProduct(body_omega));
  }
  const Eigen::Vector3d tool_velocity = (ahead.tool_m - behind.tool_m) / (2.0 * kDt);
  return energy + 0.5 * payload_kg * tool_velocity.squaredNorm();
}

class ArmDynamicsTest : public ::testing::Test {
 protected:
  ArmModel model_ = testing::reference_arm_model();
  ArmDynamics dynamics_{model_, 0.3};
  std::mt19937 rng_{20240611};
};

TEST_F(ArmDynamicsTest, MassMatrixIsSymmetricPositiveDefiniteOverRandomPoses) {
  for (int trial = 0; trial < 200; ++trial) {
    const JointMatrix mass = dynamics_.mass_matrix(random_pose(rng_));

    EXPECT_LT((mass - mass.transpose()).cwiseAbs().maxCoeff(), 1e-15);
    const Eigen::SelfAdjointEigenSolver<JointMatrix> eigen(mass);
    EXPECT_GT(eigen.eigenvalues().minCoeff(), 1e-4);
  }
}

TEST_F(ArmDynamicsTest, KineticEnergyMatchesBodyByBodyComputation) {
  for (int trial = 0; trial < 50; ++trial) {
    const JointVector q = random_pose(rng_);
    const JointVector qd = random_velocity(rng_);

    const double expected = kinetic_energy_3d(model_, 0.3, q, qd);

    EXPECT_NEAR(dynamics_.kinetic_energy(q, qd), expected, 1e-8 * (1.0 + expected));
  }
}

TEST_F(ArmDynamicsTest, PotentialEnergyMatchesBodyHeights) {
  const JointVector q = random_pose(rng_);
  const Bodies bodies = forward_kinematics(model_, q);
  double expected = 0.3 * kG * bodies.tool_m.z();
  for (std::size_t a = 0; a < kLinkCount; ++a) {
    expected += model_.links[a].mass_kg * kG * bodies.com_m[a].z();
  }

  EXPECT_NEAR(dynamics_.potential_energy(q), expected, 1e-12);
}

TEST_F(ArmDynamicsTest, GravityTorqueIsGradientOfPotentialEnergy) {
  constexpr double kStep = 1e-6;
  const JointVector q = random_pose(rng_);
  const JointVector gravity = dynamics_.gravity_torque(q);
  for (int j = 0; j < kJointCount; ++j) {
    JointVector step = JointVector::Zero();
    step(j) = kStep;
    const double slope =
        (dynamics_.potential_energy(q + step) - dynamics_.potential_energy(q - step)) /
        (2.0 * kStep);
    EXPECT_NEAR(gravity(j), slope, 1e-7) << "joint " << j + 1;
  }
}

TEST_F(ArmDynamicsTest, MassMatrixDerivativeMinusTwoCoriolisIsSkewSymmetric) {
  constexpr double kStep = 1e-6;
  for (int trial = 0; trial < 50; ++trial) {
    const JointVector q = random_pose(rng_);
    const JointVector qd = random_velocity(rng_);

    const JointMatrix mass_rate =
        (dynamics_.mass_matrix(q + kStep * qd) - dynamics_.mass_matrix(q - kStep * qd)) /
        (2.0 * kStep);
    const JointMatrix n = mass_rate - 2.0 * dynamics_.coriolis_matrix(q, qd);

    EXPECT_LT((n + n.transpose()).cwiseAbs().maxCoeff(), 1e-7);
  }
}

TEST_F(ArmDynamicsTest, ClosedFormBiasEqualsChristoffelCoriolisPlusGravity) {
  for (int trial = 0; trial < 50; ++trial) {
    const JointVector q = random_pose(rng_);
    const JointVector qd = random_velocity(rng_);

    const JointVector expected =
        dynamics_.coriolis_matrix(q, qd) * qd + dynamics_.gravity_torque(q);

    EXPECT_LT((dynamics_.bias_torque(q, qd) - expected).cwiseAbs().maxCoeff(), 1e-7);
  }
}

TEST_F(ArmDynamicsTest, YawCouplesWithThePitchChain) {
  const JointVector q = deg(0, 40, -20, 30);
  const JointVector yaw_only(2.0, 0.0, 0.0, 0.0);
  const JointVector pitch_only(0.0, 1.5, 0.0, 0.0);
  const JointVector gravity = dynamics_.gravity_torque(q);

  // Spinning the turret flings the pitch links outwards (centrifugal)...
  const JointVector from_yaw = dynamics_.bias_torque(q, yaw_only) - gravity;
  // ... and a pitch motion changes the turret's inertia, which needs a yaw torque.
  const JointVector both =
      dynamics_.bias_torque(q, yaw_only + pitch_only) - dynamics_.bias_torque(q, pitch_only);

  EXPECT_LT(from_yaw(1), -1e-3);
  EXPECT_GT(std::abs(both(0)), 1e-3);
}

TEST(ArmGravity, MatchesHandCalculationArmHorizontal) {
  // q = (0, 90, 0, 0) deg: every pitch link points horizontally forward. Links: masses
  // 0.65, 0.43, 0.20 kg; centres of mass 0.063, 0.055, 0.040 m; lengths 0.20, 0.18, 0.12 m.
  const ArmDynamics dynamics(testing::reference_arm_model(), 0.0);
  const double g4 = -kG * (0.20 * 0.040);
  const double g3 = -kG * (0.43 * 0.055 + 0.20 * (0.18 + 0.040));
  const double g2 = -kG * (0.65 * 0.063 + 0.43 * (0.20 + 0.055) + 0.20 * (0.20 + 0.18 + 0.040));

  const JointVector gravity = dynamics.gravity_torque(deg(0, 90, 0, 0));

  EXPECT_NEAR(gravity(0), 0.0, 1e-12);
  EXPECT_NEAR(gravity(1), g2, 1e-12);  // -2.3006 N m
  EXPECT_NEAR(gravity(2), g3, 1e-12);  // -0.6634 N m
  EXPECT_NEAR(gravity(3), g4, 1e-12);  // -0.0785 N m
}

TEST(ArmGravity, MatchesHandCalculationBentPose) {
  // q = (40, 30, 60, -90) deg: link 2 at 30 deg from vertical, link 3 horizontal, link 4
  // vertical. Horizontal lever arms: joint 3 sits 0.20 sin 30 = 0.10 m forward of joint 2,
  // joint 4 0.18 m forward of joint 3; link 4's mass is straight above joint 4.
  const ArmDynamics dynamics(testing::reference_arm_model(), 0.0);
  const double g4 = 0.0;
  const double g3 = -kG * (0.43 * 0.055 + 0.20 * 0.18);
  const double g2 = -kG * (0.65 * 0.063 * 0.5 + 0.43 * (0.10 + 0.055) + 0.20 * (0.10 + 0.18));

  const JointVector gravity = dynamics.gravity_torque(deg(40, 30, 60, -90));

  EXPECT_NEAR(gravity(0), 0.0, 1e-12);
  EXPECT_NEAR(gravity(1), g2, 1e-12);
  EXPECT_NEAR(gravity(2), g3, 1e-12);
  EXPECT_NEAR(gravity(3), g4, 1e-12);
}

TEST(ArmGravity, PayloadAddsItsWeightAtTheToolPoint) {
  const ArmModel model = testing::reference_arm_model();
  const JointVector horizontal = deg(0, 90, 0, 0);
  constexpr double kPayload = 0.5;

  const JointVector added = ArmDynamics(model, kPayload).gravity_torque(horizontal) -
                            ArmDynamics(model, 0.0).gravity_torque(horizontal);

  EXPECT_NEAR(added(0), 0.0, 1e-12);
  EXPECT_NEAR(added(1), -kG * kPayload * (0.20 + 0.18 + 0.12), 1e-12);
  EXPECT_NEAR(added(2), -kG * kPayload * (0.18 + 0.12), 1e-12);
  EXPECT_NEAR(added(3), -kG * kPayload * 0.12, 1e-12);
}

}  // namespace
}  // namespace mrac::sim
