#pragma once
/// The simulator's own decoupled linear model of one joint, its linearised truth: a diagnostic
/// that no law reads (a law's nominal plant is control::NominalJointModel). Eq. (4) with
/// alpha2 = 0:  theta'' = -a theta' + g_s theta + K u  (theta in deg, u in V), the gravity term
/// linearised at the pose.
#include "mrac/sim/arm_model.hpp"

namespace mrac::sim {

struct LinearisedJointModel {
  /// K [deg/s^2 per V].
  double gain_deg_s2_per_v = 0.0;
  /// a [1/s]: back-EMF plus viscous damping over the joint's own inertia.
  double damping_per_s = 0.0;
  /// g_s [1/s^2]: -dG_i/dq_i / M_ii, positive where gravity pulls the joint further away.
  double gravity_stiffness_per_s2 = 0.0;
};

/// The joint's diagonal inertia M_ii(q) (rotor included, the model's payload) with its
/// motor, gear, driver and viscous friction, and the gravity stiffness at q_rad (the joint
/// alone displaced); Coulomb friction, coupling, compliance, the drive's lag and the current
/// limit are left out. `joint_index` is 0..3.
LinearisedJointModel linearised_joint_model(const ArmModel& model, int joint_index,
                                            const JointVector& q_rad) noexcept;

}  // namespace mrac::sim
