#pragma once
// The RMS table that mrac-experiment prints: ours beside the paper's Tables 2 and 3.
#include <cstdio>
#include <vector>

#include "mrac/experiment/run_format.hpp"
#include "scenario.hpp"

namespace mrac::experiment {

/// Prints one block per speed: each law's rms_deg, rms_full_deg and max |u|, and the paper's
/// row (Tables 2 and 3: 100 Hz, no payload) for the scenarios without a payload step.
void print_rms_table(std::FILE* out, const Scenario& scenario, const std::vector<RunEntry>& runs,
                     const std::vector<RunEntry>& extra_runs);

}  // namespace mrac::experiment
