#pragma once
/// The paper's sinusoidal reference, eq. (19): q(t) = 30° sin(2πt/T), generalised per joint to
/// q(t) = offset + A sin(2πt/T + phase). Velocity and acceleration are its exact derivatives.
#include "mrac/planning/types.hpp"

namespace mrac::planning {

/// One joint's sinusoid.
struct SineJoint {
  double offset_rad = 0.0;
  double amplitude_rad = 0.0;
  double period_s = 20.0;  ///< > 0
  double phase_rad = 0.0;
};

using SineJoints = std::array<SineJoint, kJointCount>;

/// The sinusoid at trajectory time `t_s`. Before t = 0 it holds q(0) at rest (q(0) is the
/// offset for the paper's zero phase); at t = 0 the velocity jumps to A·2π/T·cos(phase), as in
/// the paper's experiment (no ramp).
/// Real-time: no allocation, locks or I/O.
Setpoint sine_setpoint(const SineJoint& sine, double t_s) noexcept;

/// Peak |velocity| A·2π/T and |acceleration| A·(2π/T)² of a sinusoid.
double sine_peak_velocity_rad_s(const SineJoint& sine) noexcept;
double sine_peak_acceleration_rad_s2(const SineJoint& sine) noexcept;

}  // namespace mrac::planning
