#pragma once
// mrac_dr's loop from the measured ultimate gain (docs/mrac_dr.md): the hand-off from the
// experiment's own Ziegler-Nichols experiment on the plant (the one pid_zn is tuned from) to the
// joints whose mrac_dr has `loop_from_ultimate_gain` on. Only measurements are handed over,
// never the simulator's parameters.
#include <cstdio>

#include "mrac/experiment/run_loop.hpp"

namespace mrac::experiment {

/// Whether any joint's mrac_dr sets its loop from the ultimate gain.
bool uses_ultimate_gain(const JointLawParams& laws) noexcept;

/// `laws` with every joint's measured Ku and Tu replaced by `ku_v_per_deg` and `tu_s` (the rule's
/// on/off and fractions are the control YAML's).
JointLawParams with_measured_ultimate_gain(JointLawParams laws, const JointValues& ku_v_per_deg,
                                           const JointValues& tu_s);

/// The same rule switched off on every joint: the configured reference model (an arm on which
/// the ultimate-gain experiment found nothing).
JointLawParams without_ultimate_gain(JointLawParams laws);

/// Per joint with the rule on: the measurement, the resulting ωn, ξ and ideal k1, k2, and |k1|/Ku.
void print_ultimate_gain_loops(std::FILE* out, const JointLawParams& laws);

}  // namespace mrac::experiment
