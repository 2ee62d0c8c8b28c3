#include "commission_step.hpp"

#include "mrac/common/units.hpp"
#include "mrac/sim/linearised_joint_model.hpp"

namespace mrac::experiment {

Result<JointLawParams> commission_step(const sim::ArmModel& arm, const JointLawParams& laws,
                                       double control_period_s, std::FILE* out) {
  CommissioningSpec spec;
  spec.control_period_s = control_period_s;
  auto models = commission_in_process(arm, spec);
  if (!models) {
    return prefix(models.error(), "--commission");
  }
  sim::JointVector q;
  for (int j = 0; j < kJointCount; ++j) {
    q(j) = rad_from_deg(arm.joints[static_cast<std::size_t>(j)].initial_position_deg);
  }
  std::fprintf(out,
               "commissioned in process (+-%g V, +-%g deg, %g deg/s, %g s per joint); the plant's "
               "linearisation is printed for the reader only, no law reads it:\n",
               spec.bounds.voltage_limit_v, spec.bounds.position_window_deg,
               spec.bounds.max_velocity_deg_s, spec.excitation_s);
  std::fprintf(out,
               "  joint  K [deg/s^2/V]        K true   error   a [1/s]          a true  error   "
               "g_s    dead time [ms]\n");
  for (int j = 0; j < kJointCount; ++j) {
    const ident::JointModelEstimate& m = (*models)[static_cast<std::size_t>(j)].model;
    const sim::LinearisedJointModel truth = sim::linearised_joint_model(arm, j, q);
    std::fprintf(out,
                 "  %5d  %8.1f +- %-7.1f %7.1f  %+5.0f%%  %6.2f +- %-5.2f  %6.2f %+5.0f%%  %5.1f  "
                 "%5.1f\n",
                 j + 1, m.gain_deg_s2_per_v.value, m.gain_deg_s2_per_v.standard_error,
                 truth.gain_deg_s2_per_v,
                 100.0 * (m.gain_deg_s2_per_v.value / truth.gain_deg_s2_per_v - 1.0),
                 m.damping_per_s.value, m.damping_per_s.standard_error, truth.damping_per_s,
                 100.0 * (m.damping_per_s.value / truth.damping_per_s - 1.0),
                 m.gravity_stiffness_per_s2.value, 1e3 * m.dead_time_s.value);
  }
  std::fprintf(out, "\n");
  return with_commissioned_nominal(laws, *models);
}

}  // namespace mrac::experiment
