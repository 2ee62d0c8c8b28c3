#pragma once
/// Rigid-body dynamics of the reference arm, eq. (1) without friction and disturbance:
///   M(q) q'' + C(q, q') q' + G(q) = tau      (joint side, SI units, docs/arm.md)
/// M includes the reflected rotor inertias N^2 Jm on its diagonal.
#include <array>

#include "mrac/sim/arm_model.hpp"

namespace mrac::sim {

/// Pure functions of (q, q') for one arm and one payload. Cheap to construct (no allocation),
/// so a payload change builds a new one.
class ArmDynamics {
 public:
  ArmDynamics(const ArmModel& model, double payload_kg) noexcept;

  /// Symmetric positive definite inertia matrix [kg m^2].
  JointMatrix mass_matrix(const JointVector& q_rad) const noexcept;
  /// C(q, q') q' + G(q) [N m].
  /// Real-time: no allocation, locks or I/O.
  JointVector bias_torque(const JointVector& q_rad, const JointVector& qd_rad_s) const noexcept;
  /// Both of the above from one evaluation of the pose terms (the simulator's hot path).
  /// Real-time: no allocation, locks or I/O.
  void mass_matrix_and_bias(const JointVector& q_rad, const JointVector& qd_rad_s,
                            JointMatrix& mass_kg_m2, JointVector& bias_nm) const noexcept;
  /// G(q) = dV/dq [N m]: the torque that holds the arm still.
  JointVector gravity_torque(const JointVector& q_rad) const noexcept;
  /// Christoffel-form C(q, q'), so that M' - 2C is skew-symmetric; dM/dq by central
  /// differences (for tests and analysis, not for the hot path).
  JointMatrix coriolis_matrix(const JointVector& q_rad, const JointVector& qd_rad_s) const noexcept;
  /// 1/2 q'^T M q' [J].
  double kinetic_energy(const JointVector& q_rad, const JointVector& qd_rad_s) const noexcept;
  /// Gravitational potential energy above the base [J].
  double potential_energy(const JointVector& q_rad) const noexcept;

  double payload_kg() const noexcept { return payload_kg_; }

 private:
  struct PoseTerms;
  PoseTerms pose_terms(const JointVector& q_rad) const noexcept;
  JointMatrix mass_matrix(const PoseTerms& pose) const noexcept;

  double payload_kg_;
  double gravity_m_s2_;
  double shoulder_height_m_;
  double moving_mass_kg_;
  double yaw_constant_inertia_kg_m2_;
  std::array<double, kLinkCount> mass_kg_{};
  std::array<double, kLinkCount> length_m_{};
  std::array<double, kLinkCount> com_m_{};
  /// Ix - Iz of each link: the yaw inertia that varies with its pitch.
  std::array<double, kLinkCount> yaw_inertia_swing_kg_m2_{};
  /// First moment of link a and everything it carries about joint a [kg m].
  std::array<double, kLinkCount> first_moment_kg_m_{};
  /// Planar inertia in absolute link angles: D_ab = planar_[a][b] cos(phi_a - phi_b).
  std::array<std::array<double, kLinkCount>, kLinkCount> planar_kg_m2_{};
  JointVector rotor_inertia_kg_m2_;
};

}  // namespace mrac::sim
