#pragma once
// mrac-experiment --scenario montecarlo --plants N --seed S (docs/experiment.md): random
// arms around the calibrated arm; on each, at both speeds, mrac_dr from the arm's commissioned
// model, pid_zn tuned on that arm, tde_ntsm and mrac with Table 1's gains. Prints the per
// law/speed/joint median, p90 and max RMS and the diverged count, checks the targets, writes
// the JSON and a box plot.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "mrac/experiment/run_loop.hpp"
#include "mrac/sim/arm_model.hpp"

namespace mrac::experiment {

struct MonteCarloInput {
  sim::ArmModel arm;    ///< the calibrated arm the plants are drawn around
  JointLawParams laws;  ///< the control YAML's
  int plants = 50;
  std::uint64_t seed = 1;
  std::filesystem::path out_dir;
  std::filesystem::path root;  ///< for tools/plot_montecarlo.py
  std::string json_path;       ///< "" = OUT/montecarlo_summary.json
  bool figures = true;
  unsigned threads = 0;  ///< 0 = every core
  /// Per arm, mrac_dr also from the simulator's linearised model (a diagnostic only: it
  /// separates the commissioned model's error from the law's) and with γ = 0; printed per arm.
  bool diagnose = false;
  /// Only these arms of the seed's sequence (indices from 0); empty: 0 .. plants − 1.
  std::vector<int> arms;
  /// Only these laws (names as in the report; a diagnostic: the targets need them all);
  /// empty: every law.
  std::vector<std::string> only_laws;
};

/// Returns the process exit code (0 also when a target is missed: that is a result).
int run_montecarlo(const MonteCarloInput& input);

}  // namespace mrac::experiment
