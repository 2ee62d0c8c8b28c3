// ns per step() of each law, through JointLaw as the services call it.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstddef>
#include <vector>

#include "law_params.hpp"
#include "lti_plant.hpp"
#include "mrac/control/joint_law.hpp"

namespace mrac::control {
namespace {

void law_step(benchmark::State& state, LawId id) {
  auto law = JointLaw::create(id, testing::joint2_params(), 0.01);
  if (!law) {
    state.SkipWithError(law.error().message.c_str());
    return;
  }
  // A precomputed closed-loop-like input sequence keeps the plant out of the timing.
  const testing::SineSum trajectory{{{30.0, 0.1}}};
  std::vector<SetpointDeg> setpoints;
  std::vector<MeasurementDeg> measurements;
  for (int k = 0; k < 1024; ++k) {
    const SetpointDeg s = trajectory.at(k * 0.01);
    setpoints.push_back(s);
    measurements.push_back({s.position_deg - 0.05 * std::sin(0.3 * k), s.velocity_deg_s});
  }
  std::size_t k = 0;
  for (auto _ : state) {
    const LawOutput out = law->step(measurements[k], setpoints[k], 0.01);
    benchmark::DoNotOptimize(out);
    k = (k + 1) & 1023U;
  }
  state.SetItemsProcessed(state.iterations());
}

BENCHMARK_CAPTURE(law_step, pid, LawId::kPid);
BENCHMARK_CAPTURE(law_step, tde_ntsm, LawId::kTdeNtsm);
BENCHMARK_CAPTURE(law_step, mrac, LawId::kMrac);
BENCHMARK_CAPTURE(law_step, mrac_dr, LawId::kMracDr);

}  // namespace
}  // namespace mrac::control
