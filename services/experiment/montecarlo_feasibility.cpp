#include "montecarlo_feasibility.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "mrac/sim/arm_dynamics.hpp"

namespace mrac::experiment {
namespace {

constexpr int kSamplesPerPeriod = 400;

double rad_from_deg(double deg) { return deg * std::numbers::pi / 180.0; }

// needed / available for one joint at speed qd_rad_s.
double load_ratio(const sim::ArmModel& arm, std::size_t j, double needed_nm, double qd_rad_s) {
  const sim::JointParameters& joint = arm.joints[j];
  if (needed_nm == 0.0) {
    return 0.0;
  }
  const double direction = needed_nm > 0.0 ? 1.0 : -1.0;
  const double emf_v = joint.torque_constant_nm_per_a * joint.gear_ratio * qd_rad_s;
  const double winding_v = arm.driver_gain_v_per_v * arm.command_limit_v;
  const double current_a = std::clamp((winding_v * direction - emf_v) / joint.resistance_ohm,
                                      -joint.current_limit_a, joint.current_limit_a);
  const double available_nm = arm.gear_efficiency * joint.gear_ratio *
                              joint.torque_constant_nm_per_a * current_a * direction;
  if (!(available_nm > 0.0)) {
    return std::numeric_limits<double>::infinity();
  }
  return std::abs(needed_nm) / available_nm;
}

double friction_nm(const sim::JointParameters& joint, double qd_rad_s) {
  const double smoothing_rad_s = rad_from_deg(joint.friction_smoothing_deg_s);
  return joint.coulomb_friction_nm * std::tanh(qd_rad_s / smoothing_rad_s) +
         joint.viscous_friction_nm_s_per_rad * qd_rad_s;
}

}  // namespace

JointValues torque_load(const sim::ArmModel& arm, double payload_kg,
                        const SineTrajectory& trajectory) {
  const sim::ArmDynamics dynamics(arm, payload_kg);
  const double amplitude_rad = rad_from_deg(trajectory.amplitude_deg);
  const double omega_rad_s = 2.0 * std::numbers::pi / trajectory.period_s;
  JointValues worst{};
  for (int k = 0; k < kSamplesPerPeriod; ++k) {
    const double phase = 2.0 * std::numbers::pi * k / kSamplesPerPeriod;
    const sim::JointVector q = sim::JointVector::Constant(amplitude_rad * std::sin(phase));
    const sim::JointVector qd =
        sim::JointVector::Constant(amplitude_rad * omega_rad_s * std::cos(phase));
    const sim::JointVector qdd =
        sim::JointVector::Constant(-amplitude_rad * omega_rad_s * omega_rad_s * std::sin(phase));
    const sim::JointVector needed = dynamics.mass_matrix(q) * qdd + dynamics.bias_torque(q, qd);
    for (std::size_t j = 0; j < kJointCount; ++j) {
      const int i = static_cast<int>(j);
      const double total_nm = needed(i) + friction_nm(arm.joints[j], qd(i));
      worst[j] = std::max(worst[j], load_ratio(arm, j, total_nm, qd(i)));
    }
  }
  return worst;
}

JointValues static_gravity_load(const sim::ArmModel& arm, double payload_kg,
                                const SineTrajectory& trajectory) {
  const sim::ArmDynamics dynamics(arm, payload_kg);
  const sim::JointVector g =
      dynamics.gravity_torque(sim::JointVector::Constant(rad_from_deg(trajectory.amplitude_deg)));
  JointValues load{};
  for (std::size_t j = 0; j < kJointCount; ++j) {
    load[j] = load_ratio(arm, j, g(static_cast<int>(j)), 0.0);
  }
  return load;
}

}  // namespace mrac::experiment
