#include "mrac/sim/linearised_joint_model.hpp"

#include "mrac/sim/arm_dynamics.hpp"

namespace mrac::sim {

// M_ii theta'' = eta N kt (g_d u - kt N theta') / R - b theta'
LinearisedJointModel linearised_joint_model(const ArmModel& model, int joint_index,
                                            const JointVector& q_rad) noexcept {
  if (joint_index < 0 || joint_index >= kJointCount) {
    return {};
  }
  const JointParameters& joint = model.joints[static_cast<std::size_t>(joint_index)];
  const ArmDynamics dynamics(model, model.payload_kg);
  const double inertia_kg_m2 = dynamics.mass_matrix(q_rad)(joint_index, joint_index);
  // G is a sum of sines of the absolute pitch angles: central differences are exact to 1e-10.
  constexpr double kStep_rad = 1e-5;
  JointVector step = JointVector::Zero();
  step(joint_index) = kStep_rad;
  const double gravity_slope_nm_per_rad =
      (dynamics.gravity_torque(JointVector(q_rad + step))(joint_index) -
       dynamics.gravity_torque(JointVector(q_rad - step))(joint_index)) /
      (2.0 * kStep_rad);
  const double torque_per_a_nm =
      model.gear_efficiency * joint.gear_ratio * joint.torque_constant_nm_per_a;
  const double back_emf_v_s_per_rad = joint.torque_constant_nm_per_a * joint.gear_ratio;
  const double gain_rad_s2_per_v =
      torque_per_a_nm * model.driver_gain_v_per_v / (joint.resistance_ohm * inertia_kg_m2);
  const double damping_nm_s_per_rad =
      torque_per_a_nm * back_emf_v_s_per_rad / joint.resistance_ohm +
      joint.viscous_friction_nm_s_per_rad;
  return {deg_from_rad(gain_rad_s2_per_v), damping_nm_s_per_rad / inertia_kg_m2,
          -gravity_slope_nm_per_rad / inertia_kg_m2};
}

}  // namespace mrac::sim
