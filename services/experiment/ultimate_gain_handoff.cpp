#include "ultimate_gain_handoff.hpp"

#include <cmath>

#include "mrac/control/mrac_dr.hpp"

namespace mrac::experiment {

bool uses_ultimate_gain(const JointLawParams& laws) noexcept {
  for (const control::LawParams& joint : laws) {
    if (joint.mrac_dr.loop_from_ultimate_gain.on()) {
      return true;
    }
  }
  return false;
}

JointLawParams with_measured_ultimate_gain(JointLawParams laws, const JointValues& ku_v_per_deg,
                                           const JointValues& tu_s) {
  for (std::size_t j = 0; j < laws.size(); ++j) {
    laws[j].mrac_dr.loop_from_ultimate_gain.measured =
        control::UltimateGainMeasurement{.gain_v_per_deg = ku_v_per_deg[j], .period_s = tu_s[j]};
  }
  return laws;
}

JointLawParams without_ultimate_gain(JointLawParams laws) {
  for (control::LawParams& joint : laws) {
    joint.mrac_dr.loop_from_ultimate_gain.gain_fraction = 0.0;
  }
  return laws;
}

void print_ultimate_gain_loops(std::FILE* out, const JointLawParams& laws) {
  std::fprintf(out,
               "mrac_dr loop from the measured ultimate gain (wn = min(sqrt(rho Ku K0), beta 2 "
               "pi/Tu)):\n  joint  Ku [V/deg]  Tu [s]   rho    beta   wn [rad/s]  xi      k1 "
               "[V/deg]  k2 [V s/deg]  |k1|/Ku\n");
  for (std::size_t j = 0; j < laws.size(); ++j) {
    const control::UltimateGainLoopParams& loop = laws[j].mrac_dr.loop_from_ultimate_gain;
    if (!loop.on() || !loop.measured) {
      continue;
    }
    const control::MracDrParams params = control::resolved(laws[j].mrac_dr);
    const control::ReferenceModelParams& reference = params.mrac.reference_model;
    const control::NominalJointModel& nominal = params.mrac.nominal;
    const control::AdaptiveGains ideal =
        control::ideal_gains(nominal.gain_deg_s2_per_v, nominal.damping_per_s,
                             reference.natural_frequency_rad_s, reference.damping_ratio);
    std::fprintf(out,
                 "  %5zu  %10.4f  %6.3f   %5.3f  %5.3f  %10.2f  %6.3f  %10.4f  %12.5f  %7.3f\n",
                 j + 1, loop.measured->gain_v_per_deg, loop.measured->period_s, loop.gain_fraction,
                 loop.max_bandwidth_fraction, reference.natural_frequency_rad_s,
                 reference.damping_ratio, ideal.k1_v_per_deg, ideal.k2_v_s_per_deg,
                 std::abs(ideal.k1_v_per_deg) / loop.measured->gain_v_per_deg);
  }
  std::fprintf(out, "\n");
}

}  // namespace mrac::experiment
