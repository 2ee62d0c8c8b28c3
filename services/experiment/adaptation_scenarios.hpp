#pragma once
// The adaptation scenarios (docs/experiment.md, "Robust adaptation"):
//   adapt_start    mrac_dr from initial gains ×0.3, ×3 and zero, each modification on and off:
//                  RMS over 30-40 s against the run started from the nominal gains;
//   adapt_noise    σ = 0.1° position noise on every joint for 600 s: gains within bounds,
//                  RMS of the last 60 s against 60-120 s, divergence;
//   adapt_payload  the +0.5 kg step at 20 s: adapted against γ = 0, and a figure of k̂1, k̂2, φ̂
//                  against the ideal gains of the plant before and after the step.
#include <filesystem>
#include <string>

#include "mrac/experiment/run_loop.hpp"
#include "mrac/sim/arm_model.hpp"

namespace mrac::experiment {

struct AdaptationScenarioInput {
  sim::ArmModel arm;
  JointLawParams laws;  ///< the control YAML's; mrac_dr's nominal model is never the plant's
  std::filesystem::path out_dir;
  std::filesystem::path root;  ///< for tools/*.py
  std::string json_path;       ///< "" = OUT/<scenario>_summary.json
  bool figures = true;
  unsigned threads = 0;  ///< 0 = every core
};

bool is_adaptation_scenario(const std::string& name) noexcept;

/// Runs, prints and writes the scenario's JSON; returns the process exit code.
/// mrac_dr runs with its loop guard off: these scenarios measure the adaptation itself.
int run_adaptation_scenario(const std::string& name, const AdaptationScenarioInput& input);

}  // namespace mrac::experiment
