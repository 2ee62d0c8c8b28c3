// Cost of one whole experiment run (40 s of the paper's trajectory, four joints, one law) on
// the simulated arm, at 100 Hz and 1 kHz. The per-step cost of each law is in control_bench
// and the arm's cost per simulated second in sim_bench; this adds the loop and the recording.
#include <benchmark/benchmark.h>

#include <string>

#include "mrac/config/arm_config.hpp"
#include "mrac/config/control_config.hpp"
#include "mrac/experiment/run_loop.hpp"

namespace mrac::experiment {
namespace {

const std::string kRoot = MRAC_SOURCE_DIR;

void whole_run(benchmark::State& state, control::LawId law) {
  auto arm = config::load_arm_model_file(kRoot + "/deploy/robots/arm4.yaml");
  auto control = config::load_control_config_file(kRoot + "/deploy/control/paper.yaml");
  if (!arm || !control || control->joints.size() != kJointCount) {
    state.SkipWithError("cannot load deploy/robots/arm4.yaml or deploy/control/paper.yaml");
    return;
  }
  JointLawParams laws;
  for (std::size_t j = 0; j < laws.size(); ++j) {
    laws[j] = control->joints[j];
  }
  const RunSpec spec{.law = law,
                     .trajectory = {.amplitude_deg = 30.0, .period_s = 10.0},
                     .control_period_s = 1.0 / static_cast<double>(state.range(0)),
                     .duration_s = 40.0,
                     .window_start_s = 2.0,
                     .payload = std::nullopt};
  for (auto _ : state) {
    auto result = run(*arm, laws, spec);
    if (!result) {
      state.SkipWithError(result.error().message.c_str());
      return;
    }
    benchmark::DoNotOptimize(result->summary);
  }
  // Inverted rate of (simulated seconds · 1e-9) per iteration: wall ns per simulated second.
  state.counters["ns_per_simulated_s"] =
      benchmark::Counter(spec.duration_s * 1e-9, benchmark::Counter::kIsIterationInvariantRate |
                                                     benchmark::Counter::kInvert);
  state.SetLabel("time = one 40 s run; arg = control rate [Hz]");
}

BENCHMARK_CAPTURE(whole_run, pid, control::LawId::kPid)
    ->Arg(100)
    ->Arg(1000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(whole_run, tde_ntsm, control::LawId::kTdeNtsm)
    ->Arg(100)
    ->Arg(1000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(whole_run, mrac, control::LawId::kMrac)
    ->Arg(100)
    ->Arg(1000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(whole_run, mrac_dr, control::LawId::kMracDr)
    ->Arg(100)
    ->Arg(1000)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace mrac::experiment
