#include "mrac/sim/arm_dynamics.hpp"

#include <cmath>

// Closed form of the Lagrangian (docs/arm.md). Pitch links use absolute angles
// phi_a = q2 + ... + q(a+2), so that the planar kinetic energy is 1/2 phi'^T D(phi) phi' with
// D_ab = planar_[a][b] cos(phi_a - phi_b); the joint-space terms are T^T (.) T with T the
// lower-triangular matrix of ones (phi = T q). The yaw inertia M11 depends on the pitch pose,
// which couples joint 1 to the pitch chain through C(q, q').

namespace mrac::sim {

struct ArmDynamics::PoseTerms {
  std::array<double, kLinkCount> sin_phi{};
  std::array<double, kLinkCount> cos_phi{};
  /// Horizontal distance of each link's centre of mass from the yaw axis.
  std::array<double, kLinkCount> com_radius_m{};
  double tool_radius_m = 0.0;
};

ArmDynamics::ArmDynamics(const ArmModel& model, double payload_kg) noexcept
    : payload_kg_(payload_kg),
      gravity_m_s2_(model.gravity_m_s2),
      shoulder_height_m_(model.shoulder_height_m),
      moving_mass_kg_(payload_kg),
      yaw_constant_inertia_kg_m2_(model.turret_inertia_kg_m2) {
  for (int a = 0; a < kLinkCount; ++a) {
    const LinkParameters& link = model.links[static_cast<std::size_t>(a)];
    const auto i = static_cast<std::size_t>(a);
    mass_kg_[i] = link.mass_kg;
    length_m_[i] = link.length_m;
    com_m_[i] = link.com_m;
    yaw_inertia_swing_kg_m2_[i] = link.inertia_x_kg_m2 - link.inertia_z_kg_m2;
    yaw_constant_inertia_kg_m2_ += link.inertia_z_kg_m2;
    moving_mass_kg_ += link.mass_kg;
  }
  // Mass carried beyond each link's distal joint, tool payload included.
  std::array<double, kLinkCount> carried_kg{};
  double beyond_kg = payload_kg;
  for (int a = kLinkCount - 1; a >= 0; --a) {
    const auto i = static_cast<std::size_t>(a);
    carried_kg[i] = beyond_kg;
    beyond_kg += mass_kg_[i];
  }
  for (std::size_t a = 0; a < kLinkCount; ++a) {
    const LinkParameters& link = model.links[a];
    first_moment_kg_m_[a] = link.mass_kg * link.com_m + carried_kg[a] * link.length_m;
    planar_kg_m2_[a][a] = link.mass_kg * link.com_m * link.com_m + link.inertia_y_kg_m2 +
                          carried_kg[a] * link.length_m * link.length_m;
  }
  for (std::size_t a = 0; a < kLinkCount; ++a) {
    for (std::size_t b = a + 1; b < kLinkCount; ++b) {
      planar_kg_m2_[a][b] = length_m_[a] * first_moment_kg_m_[b];
      planar_kg_m2_[b][a] = planar_kg_m2_[a][b];
    }
  }
  for (int j = 0; j < kJointCount; ++j) {
    const JointParameters& joint = model.joints[static_cast<std::size_t>(j)];
    rotor_inertia_kg_m2_(j) = joint.gear_ratio * joint.gear_ratio * joint.rotor_inertia_kg_m2;
  }
}

ArmDynamics::PoseTerms ArmDynamics::pose_terms(const JointVector& q_rad) const noexcept {
  PoseTerms pose;
  double phi_rad = 0.0;
  double radius_m = 0.0;
  for (std::size_t a = 0; a < kLinkCount; ++a) {
    phi_rad += q_rad(static_cast<Eigen::Index>(a) + 1);
    pose.sin_phi[a] = std::sin(phi_rad);
    pose.cos_phi[a] = std::cos(phi_rad);
    pose.com_radius_m[a] = radius_m + com_m_[a] * pose.sin_phi[a];
    radius_m += length_m_[a] * pose.sin_phi[a];
  }
  pose.tool_radius_m = radius_m;
  return pose;
}

JointMatrix ArmDynamics::mass_matrix(const PoseTerms& pose) const noexcept {
  JointMatrix mass = JointMatrix::Zero();
  double yaw = yaw_constant_inertia_kg_m2_ + payload_kg_ * pose.tool_radius_m * pose.tool_radius_m;
  for (std::size_t a = 0; a < kLinkCount; ++a) {
    yaw += mass_kg_[a] * pose.com_radius_m[a] * pose.com_radius_m[a] +
           yaw_inertia_swing_kg_m2_[a] * pose.sin_phi[a] * pose.sin_phi[a];
  }
  mass(0, 0) = yaw;
  // M_pitch = T^T D T, i.e. M(i, j) = sum of D_ab over a >= i, b >= j.
  double planar[kLinkCount][kLinkCount];
  for (std::size_t a = 0; a < kLinkCount; ++a) {
    for (std::size_t b = 0; b < kLinkCount; ++b) {
      const double cos_ab = pose.cos_phi[a] * pose.cos_phi[b] + pose.sin_phi[a] * pose.sin_phi[b];
      planar[a][b] = planar_kg_m2_[a][b] * cos_ab;
    }
  }
  for (int i = kLinkCount - 1; i >= 0; --i) {
    for (int j = kLinkCount - 1; j >= 0; --j) {
      double sum = planar[i][j];
      if (i + 1 < kLinkCount) {
        sum += mass(i + 2, j + 1);
      }
      if (j + 1 < kLinkCount) {
        sum += mass(i + 1, j + 2);
      }
      if (i + 1 < kLinkCount && j + 1 < kLinkCount) {
        sum -= mass(i + 2, j + 2);
      }
      mass(i + 1, j + 1) = sum;
    }
  }
  mass.diagonal() += rotor_inertia_kg_m2_;
  return mass;
}

JointMatrix ArmDynamics::mass_matrix(const JointVector& q_rad) const noexcept {
  return mass_matrix(pose_terms(q_rad));
}

void ArmDynamics::mass_matrix_and_bias(const JointVector& q_rad, const JointVector& qd_rad_s,
                                       JointMatrix& mass_kg_m2,
                                       JointVector& bias_nm) const noexcept {
  const PoseTerms pose = pose_terms(q_rad);
  mass_kg_m2 = mass_matrix(pose);

  std::array<double, kLinkCount> phid_rad_s{};
  double phid = 0.0;
  for (std::size_t a = 0; a < kLinkCount; ++a) {
    phid += qd_rad_s(static_cast<Eigen::Index>(a) + 1);
    phid_rad_s[a] = phid;
  }
  // dM11/dphi_a: the yaw inertia's sensitivity to each link's pitch.
  std::array<double, kLinkCount> yaw_slope{};
  double outboard_moment = payload_kg_ * pose.tool_radius_m;
  for (int ia = kLinkCount - 1; ia >= 0; --ia) {
    const auto a = static_cast<std::size_t>(ia);
    yaw_slope[a] =
        2.0 * pose.cos_phi[a] *
            (mass_kg_[a] * com_m_[a] * pose.com_radius_m[a] + length_m_[a] * outboard_moment) +
        2.0 * yaw_inertia_swing_kg_m2_[a] * pose.sin_phi[a] * pose.cos_phi[a];
    outboard_moment += mass_kg_[a] * pose.com_radius_m[a];
  }
  const double yaw_rate = qd_rad_s(0);
  double yaw_inertia_rate = 0.0;
  std::array<double, kLinkCount> pitch_bias{};
  for (std::size_t a = 0; a < kLinkCount; ++a) {
    double centrifugal = 0.0;
    for (std::size_t b = 0; b < kLinkCount; ++b) {
      if (b != a) {
        const double sin_ab = pose.sin_phi[a] * pose.cos_phi[b] - pose.cos_phi[a] * pose.sin_phi[b];
        centrifugal += planar_kg_m2_[a][b] * sin_ab * phid_rad_s[b] * phid_rad_s[b];
      }
    }
    pitch_bias[a] = centrifugal - 0.5 * yaw_slope[a] * yaw_rate * yaw_rate -
                    gravity_m_s2_ * first_moment_kg_m_[a] * pose.sin_phi[a];
    yaw_inertia_rate += yaw_slope[a] * phid_rad_s[a];
  }
  bias_nm(0) = yaw_inertia_rate * yaw_rate;
  double suffix = 0.0;
  for (int a = kLinkCount - 1; a >= 0; --a) {
    suffix += pitch_bias[static_cast<std::size_t>(a)];
    bias_nm(a + 1) = suffix;
  }
}

JointVector ArmDynamics::bias_torque(const JointVector& q_rad,
                                     const JointVector& qd_rad_s) const noexcept {
  JointMatrix mass;
  JointVector bias;
  mass_matrix_and_bias(q_rad, qd_rad_s, mass, bias);
  return bias;
}

JointVector ArmDynamics::gravity_torque(const JointVector& q_rad) const noexcept {
  const PoseTerms pose = pose_terms(q_rad);
  JointVector gravity = JointVector::Zero();
  double suffix = 0.0;
  for (int a = kLinkCount - 1; a >= 0; --a) {
    const auto i = static_cast<std::size_t>(a);
    suffix -= gravity_m_s2_ * first_moment_kg_m_[i] * pose.sin_phi[i];
    gravity(a + 1) = suffix;
  }
  return gravity;
}

JointMatrix ArmDynamics::coriolis_matrix(const JointVector& q_rad,
                                         const JointVector& qd_rad_s) const noexcept {
  constexpr double kStep_rad = 1e-6;
  std::array<JointMatrix, kJointCount> mass_slope;
  for (int k = 0; k < kJointCount; ++k) {
    JointVector step = JointVector::Zero();
    step(k) = kStep_rad;
    mass_slope[static_cast<std::size_t>(k)] =
        (mass_matrix(JointVector(q_rad + step)) - mass_matrix(JointVector(q_rad - step))) /
        (2.0 * kStep_rad);
  }
  JointMatrix coriolis = JointMatrix::Zero();
  for (int i = 0; i < kJointCount; ++i) {
    for (int j = 0; j < kJointCount; ++j) {
      for (int k = 0; k < kJointCount; ++k) {
        const auto uk = static_cast<std::size_t>(k);
        const auto uj = static_cast<std::size_t>(j);
        const auto ui = static_cast<std::size_t>(i);
        coriolis(i, j) += 0.5 *
                          (mass_slope[uk](i, j) + mass_slope[uj](i, k) - mass_slope[ui](j, k)) *
                          qd_rad_s(k);
      }
    }
  }
  return coriolis;
}

double ArmDynamics::kinetic_energy(const JointVector& q_rad,
                                   const JointVector& qd_rad_s) const noexcept {
  return 0.5 * qd_rad_s.dot(mass_matrix(q_rad) * qd_rad_s);
}

double ArmDynamics::potential_energy(const JointVector& q_rad) const noexcept {
  const PoseTerms pose = pose_terms(q_rad);
  double height_moment = moving_mass_kg_ * shoulder_height_m_;
  for (std::size_t a = 0; a < kLinkCount; ++a) {
    height_moment += first_moment_kg_m_[a] * pose.cos_phi[a];
  }
  return gravity_m_s2_ * height_moment;
}

}  // namespace mrac::sim
