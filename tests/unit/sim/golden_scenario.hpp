#pragma once
// A driven run of the arm (commands, a brake engaged and released, a payload step, hard
// stops) hashed bit for bit: the golden values in arm_effects_test.cpp were produced by the
// ideal plant (commit edcee59) running this same scenario.
#include <bit>
#include <cmath>
#include <cstdint>
template <class Arm, class Vec>
std::uint64_t run_scenario(Arm& arm, Vec& final_q, Vec& final_qd) {
  std::uint64_t hash = 1469598103934665603ULL;
  const auto mix = [&](double value) {
    hash ^= std::bit_cast<std::uint64_t>(value);
    hash *= 1099511628211ULL;
  };
  for (int n = 0; n < 600; ++n) {
    const double t = 0.01 * n;
    for (int j = 0; j < 4; ++j) {
      arm.set_command_v(j, (j == 3 ? 6.0 : 2.5) * std::sin(1.3 * t + j));
      arm.set_brake(j, j == 2 && n >= 200 && n < 350);
    }
    if (n == 300) {
      arm.set_payload_kg(0.4);
    }
    arm.advance(0.01);
    for (int j = 0; j < 4; ++j) {
      mix(arm.position_rad()(j));
      mix(arm.velocity_rad_s()(j));
      mix(arm.current_a()(j));
      mix(static_cast<double>(arm.encoder_counts(j)));
    }
  }
  final_q = arm.position_rad();
  final_qd = arm.velocity_rad_s();
  return hash;
}
