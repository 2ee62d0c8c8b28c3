#include "mrac/planning/controlled_stop.hpp"

#include <algorithm>
#include <cmath>

namespace mrac::planning {
namespace {

/// The state after `t_s` of constant jerk `jerk` from (p, v, a).
Setpoint integrate(double p, double v, double a, double jerk, double t_s) noexcept {
  return {p + t_s * (v + t_s * (a / 2.0 + t_s * jerk / 6.0)), v + t_s * (a + t_s * jerk / 2.0),
          a + t_s * jerk};
}

}  // namespace

ControlledStop::ControlledStop(const Setpoint& start, double acceleration_limit_rad_s2,
                               double jerk_limit_rad_s3) noexcept {
  const double a_max = acceleration_limit_rad_s2;
  const double j_max = jerk_limit_rad_s3;
  const double v0 = start.velocity_rad_s;
  const double a0 = std::clamp(start.acceleration_rad_s2, -a_max, a_max);

  // Velocity reached by ramping the acceleration straight to zero; its sign is the motion to
  // brake. In the frame where that motion is positive, the acceleration goes a0 -> -peak
  // (jerk -j), stays at -peak, then -peak -> 0 (jerk +j); the velocity change cancels v0:
  //   v0 + a0²/(2j) - peak²/j - peak·t_hold = 0.
  const double free_velocity = v0 + a0 * std::abs(a0) / (2.0 * j_max);
  const double direction = free_velocity >= 0.0 ? 1.0 : -1.0;
  const double v = direction * v0;
  const double a = direction * a0;
  const double brake_term = j_max * v + a * a / 2.0;  // >= 0, and peak >= -a
  double peak = std::sqrt(std::max(brake_term, 0.0));
  double hold_s = 0.0;
  if (peak > a_max) {
    peak = a_max;
    hold_s = (brake_term - a_max * a_max) / (j_max * a_max);
  }
  const std::array<double, 3> durations_s = {std::max((a + peak) / j_max, 0.0), hold_s,
                                             peak / j_max};
  const std::array<double, 3> jerks = {-direction * j_max, 0.0, direction * j_max};

  Setpoint state{start.position_rad, v0, a0};
  double t_s = 0.0;
  for (std::size_t i = 0; i < phases_.size(); ++i) {
    phases_[i] = {t_s, state.position_rad, state.velocity_rad_s, state.acceleration_rad_s2,
                  jerks[i]};
    state = integrate(state.position_rad, state.velocity_rad_s, state.acceleration_rad_s2, jerks[i],
                      durations_s[i]);
    t_s += durations_s[i];
  }
  end_s_ = t_s;
  final_position_rad_ = state.position_rad;
}

Setpoint ControlledStop::sample(double t_s) const noexcept {
  if (t_s >= end_s_) {
    return {final_position_rad_, 0.0, 0.0};
  }
  t_s = std::max(t_s, 0.0);
  std::size_t i = phases_.size() - 1;
  while (i > 0 && t_s < phases_[i].start_s) {
    --i;
  }
  const Phase& phase = phases_[i];
  return integrate(phase.position_rad, phase.velocity_rad_s, phase.acceleration_rad_s2,
                   phase.jerk_rad_s3, t_s - phase.start_s);
}

}  // namespace mrac::planning
