#pragma once
// The random arms of the Monte-Carlo (docs/experiment.md), drawn around the calibrated arm.
#include <cstdint>
#include <string>

#include "mrac/experiment/run_loop.hpp"
#include "mrac/sim/arm_model.hpp"

namespace mrac::experiment {

/// What was drawn for one arm: the factors on the calibrated arm's values.
struct ArmDraw {
  JointValues link_mass_scale{};     ///< ×0.5-2 on link j's mass (joint 1 has none: 1)
  JointValues link_inertia_scale{};  ///< ×0.5-2 (joint 1: the turret's)
  JointValues friction_scale{};      ///< ×0.5-3 on Coulomb, viscous and static friction
  JointValues motor_gain_scale{};    ///< ×0.6-1.5 on the torque constant (K ∝ kt)
  JointValues lag_scale{};           ///< ×0.5-2 on the drive's time constant
  JointValues dead_time_scale{};     ///< ×0.5-2 on the drive's dead time
  JointValues noise_deg{};           ///< 0-0.1° position noise
  double payload_kg = 0.0;           ///< 0-1 kg at the start
  bool payload_step = false;         ///< +0.5 kg at 20 s (every other arm)
  std::uint64_t noise_seed = 1;
};

/// Plant `index` of the Monte-Carlo with seed `seed`: every factor log-uniform in its range
/// (noise and payload uniform), from a generator seeded with (seed, index) alone, so that a
/// plant does not depend on N or on the order the plants run in.
ArmDraw draw_arm(std::uint64_t seed, int index);

/// `base` with `draw` applied.
sim::ArmModel apply_draw(const sim::ArmModel& base, const ArmDraw& draw);

/// {"link_mass_scale": [4], ...} for the JSON.
std::string draw_json(const ArmDraw& draw);

}  // namespace mrac::experiment
