#pragma once
// mrac-experiment --commission (docs/commissioning.md): the arm is commissioned in process before the runs,
// and mrac_dr (and the paper's MRAC, for its initial gains) use the commissioned nominal
// models instead of the control YAML's.
#include <cstdio>

#include "mrac/experiment/commissioning.hpp"

namespace mrac::experiment {

/// Commissions `arm` at `control_period_s` with the default bounds, prints the identified
/// models (and, for the reader only, their error against the simulator's linearised plant) to
/// `out`, and returns `laws` with the commissioned nominal models.
Result<JointLawParams> commission_step(const sim::ArmModel& arm, const JointLawParams& laws,
                                       double control_period_s, std::FILE* out);

}  // namespace mrac::experiment
