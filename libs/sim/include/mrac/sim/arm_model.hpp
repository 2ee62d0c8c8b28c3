#pragma once
/// The parameters of the reference 4-DOF arm (docs/arm.md), loaded once and then const.
/// Joint indices in code are 0..3 (joints 1..4 of the YAML and the paper).
#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "mrac/common/units.hpp"
#include "mrac/msg/wire.hpp"

namespace mrac::sim {

inline constexpr int kJointCount = wire::kJointCount;
/// Links 2, 3 and 4 (carried by joints 2, 3 and 4); `links[0]` is link 2.
inline constexpr int kLinkCount = 3;

using JointVector = Eigen::Matrix<double, kJointCount, 1>;
using JointMatrix = Eigen::Matrix4d;

/// One joint: its motor, gear, joint-side friction, encoder, brake and limits.
struct JointParameters {
  double resistance_ohm = 0.0;
  /// Also the back-EMF constant [V·s/rad].
  double torque_constant_nm_per_a = 0.0;
  double rotor_inertia_kg_m2 = 0.0;
  /// Motor turns per joint turn.
  double gear_ratio = 1.0;
  double current_limit_a = 0.0;
  double coulomb_friction_nm = 0.0;
  double viscous_friction_nm_s_per_rad = 0.0;
  /// Velocity scale of the tanh that smooths the Coulomb friction.
  double friction_smoothing_deg_s = 0.3;
  double encoder_resolution_deg = 0.01;
  double brake_torque_nm = 0.0;
  /// Hard stops of the plant.
  double min_position_deg = -180.0;
  double max_position_deg = 180.0;
  /// Rated joint speed, for drives and safety; the plant itself does not enforce it.
  double velocity_limit_deg_s = 180.0;
  double initial_position_deg = 0.0;

  // Non-ideal effects (docs/arm.md); each is off at its default, which leaves the rigid,
  // noise-free ideal plant bit for bit.
  /// Standard deviation of the Gaussian position-sensor noise, added before quantisation [deg].
  double position_noise_deg = 0.0;
  /// The drive's voltage loop as a first-order lag: motor voltage' = (g u - V) / tau [s].
  double drive_time_constant_s = 0.0;
  /// Transport delay from the applied command to the voltage loop [s].
  double drive_dead_time_s = 0.0;
  /// Torsional stiffness between the motor (gear output) and the link [N m/rad]; 0 = rigid.
  /// With it on, the encoder reads the link and the rotor inertia moves with the motor side.
  double joint_stiffness_nm_per_rad = 0.0;
  /// Damping in parallel with that spring [N m s/rad].
  double joint_damping_nm_s_per_rad = 0.0;
  /// Total free play of the gear output [deg]: a dead zone in the spring (needs stiffness).
  double backlash_deg = 0.0;
  /// Breakaway friction at zero speed [N m] (Stribeck); 0 = none, else >= coulomb_friction_nm.
  double static_friction_nm = 0.0;
  /// Velocity scale of the Stribeck decay from static to Coulomb friction.
  double stribeck_velocity_deg_s = 1.0;
};

/// One pitch link: a rigid body whose centre of mass lies on its long axis.
struct LinkParameters {
  double mass_kg = 0.0;
  /// From its proximal joint to the next joint (link 4: to the tool point).
  double length_m = 0.0;
  /// Centre of mass distance from the proximal joint, along the link.
  double com_m = 0.0;
  /// Principal inertias about the centre of mass: x (in the arm plane), y (the pitch axis),
  /// z (the long axis).
  double inertia_x_kg_m2 = 0.0;
  double inertia_y_kg_m2 = 0.0;
  double inertia_z_kg_m2 = 0.0;
};

/// The whole arm. Joint 1 is yaw about the vertical; joints 2-4 are parallel horizontal pitch
/// axes; q2 = q3 = q4 = 0 points the arm straight up.
struct ArmModel {
  std::array<JointParameters, kJointCount> joints{};
  std::array<LinkParameters, kLinkCount> links{};
  /// Turret (everything that turns with joint 1 below the shoulder) about the vertical.
  double turret_inertia_kg_m2 = 0.0;
  /// Height of the joint 2 axis above the base.
  double shoulder_height_m = 0.0;
  /// Fraction of the motor torque that reaches the joint.
  double gear_efficiency = 1.0;
  /// Motor voltage per volt of command (voltage-mode driver).
  double driver_gain_v_per_v = 1.0;
  /// The drive input is clamped to +-command_limit_v.
  double command_limit_v = wire::kMaxVoltage_v;
  /// Largest internal RK4 step.
  double max_step_s = 0.5e-3;
  /// Point mass at the tool point at start-up.
  double payload_kg = 0.0;
  double gravity_m_s2 = kGravity_m_s2;
  /// Seed of the position-sensor noise; the same seed gives the same sequence.
  std::uint64_t seed = 1;
};

}  // namespace mrac::sim
