// Cost of simulating the arm: ns per simulated second at 0.5 ms RK4 steps, driven as a
// 100 Hz and a 1 kHz control loop would drive it.
#include <benchmark/benchmark.h>

#include <cmath>

#include "mrac/sim/arm.hpp"
#include "reference_arm.hpp"

namespace mrac::sim {
namespace {

void simulated_second(benchmark::State& state) {
  const double period_s = 1.0 / static_cast<double>(state.range(0));
  const int cycles = static_cast<int>(state.range(0));
  Arm arm(testing::reference_arm_model());
  double t_s = 0.0;
  for (auto _ : state) {
    for (int cycle = 0; cycle < cycles; ++cycle) {
      const double u_v = 2.0 * std::sin(2.0 * 3.141592653589793 * 0.5 * t_s);
      for (int j = 0; j < kJointCount; ++j) {
        arm.set_command_v(j, u_v);
      }
      arm.advance(period_s);
      t_s += period_s;
    }
    benchmark::DoNotOptimize(arm.position_rad());
  }
  state.SetLabel("time = ns per simulated second");
}
BENCHMARK(simulated_second)->Arg(100)->Arg(1000)->Unit(benchmark::kNanosecond);

void mass_matrix_and_bias(benchmark::State& state) {
  const ArmDynamics dynamics(testing::reference_arm_model(), 0.5);
  JointVector q(0.1, 0.4, -0.3, 0.2);
  const JointVector qd(0.5, -0.2, 0.3, 0.1);
  JointMatrix mass;
  JointVector bias;
  for (auto _ : state) {
    dynamics.mass_matrix_and_bias(q, qd, mass, bias);
    benchmark::DoNotOptimize(mass);
    benchmark::DoNotOptimize(bias);
    q(1) += 1e-9;
  }
}
BENCHMARK(mass_matrix_and_bias);

}  // namespace
}  // namespace mrac::sim
