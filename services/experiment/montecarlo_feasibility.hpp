#pragma once
// Can the motors of an arm drive the paper's trajectory at all (docs/experiment.md, "The
// Monte-Carlo")? The torque the trajectory needs, from the simulator's own rigid-body dynamics
// and friction, against the torque each motor gives at that speed under the ±5 V command
// (24 V at the winding, minus the back-EMF, within the current limit), sampled along one period.
// A necessary condition only: an arm that passes may still be too soft or too delayed to hold.
#include "mrac/experiment/run_loop.hpp"
#include "mrac/sim/arm_model.hpp"

namespace mrac::experiment {

/// Per joint, the largest |torque needed| / (torque available in that direction) along
/// q = A·sin(2πt/T) on every joint (all in phase), with `payload_kg` at the tool point:
/// needed = M(q)q̈ + C(q, q̇)q̇ + G(q) + Coulomb·tanh(q̇/q̇s) + viscous·q̇,
/// available = η·N·kt·clamp((g·u_max·sign − kt·N·q̇)/R, ±I_max)·sign (sign: that of needed).
/// > 1: no law can follow the trajectory on that joint. When the back-EMF alone exceeds the
/// voltage, the ratio is +inf.
JointValues torque_load(const sim::ArmModel& arm, double payload_kg,
                        const SineTrajectory& trajectory);

/// The same with the arm held still at the trajectory's peak (every joint at +A): the static
/// check the Monte-Carlo used before (gravity over the stalled motor's torque).
JointValues static_gravity_load(const sim::ArmModel& arm, double payload_kg,
                                const SineTrajectory& trajectory);

}  // namespace mrac::experiment
