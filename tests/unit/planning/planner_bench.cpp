// Cost of one cycle's planning: sampling each segment kind for all four joints, and planning a
// synchronised move.
#include <benchmark/benchmark.h>

#include "mrac/common/units.hpp"
#include "mrac/planning/planner.hpp"

namespace mrac::planning {
namespace {

ArmLimits arm_limits() {
  ArmLimits limits{};
  for (auto& l : limits) {
    l = {rad_from_deg(-120.0), rad_from_deg(120.0), rad_from_deg(180.0), rad_from_deg(360.0),
         rad_from_deg(3600.0)};
  }
  return limits;
}

void BM_SampleSine(benchmark::State& state) {
  Planner planner(arm_limits(), 0.01);
  SineJoints sine{};
  for (auto& s : sine) {
    s = {0.0, rad_from_deg(30.0), 20.0, 0.0};
  }
  (void)planner.start_sine(sine, 0.0, 0);
  std::uint64_t seq = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(planner.sample(++seq));
  }
}
BENCHMARK(BM_SampleSine);

void BM_SampleMove(benchmark::State& state) {
  Planner planner(arm_limits(), 0.001);
  (void)planner.start_move({0.5, -0.5, 1.0, 0.2}, 1.0, 0);
  std::uint64_t seq = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(planner.sample(++seq % 2000));
  }
}
BENCHMARK(BM_SampleMove);

void BM_PlanMove(benchmark::State& state) {
  Planner planner(arm_limits(), 0.01);
  double goal = 0.1;
  for (auto _ : state) {
    goal = -goal;
    benchmark::DoNotOptimize(planner.start_move({goal, 0.2, -0.3, 0.4}, 1.0, 0));
  }
}
BENCHMARK(BM_PlanMove);

}  // namespace
}  // namespace mrac::planning
