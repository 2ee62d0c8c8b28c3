#include "mrac/planning/sine.hpp"

#include <cmath>
#include <numbers>

namespace mrac::planning {
namespace {

double angular_frequency_rad_s(const SineJoint& sine) noexcept {
  return 2.0 * std::numbers::pi / sine.period_s;
}

}  // namespace

Setpoint sine_setpoint(const SineJoint& sine, double t_s) noexcept {
  if (t_s < 0.0) {
    return {sine.offset_rad + sine.amplitude_rad * std::sin(sine.phase_rad), 0.0, 0.0};
  }
  // eq. (19) with offset and phase; the derivatives are exact.
  const double omega = angular_frequency_rad_s(sine);
  const double angle = 2.0 * std::numbers::pi * t_s / sine.period_s + sine.phase_rad;
  const double s = std::sin(angle);
  return {sine.offset_rad + sine.amplitude_rad * s, sine.amplitude_rad * omega * std::cos(angle),
          -sine.amplitude_rad * omega * omega * s};
}

double sine_peak_velocity_rad_s(const SineJoint& sine) noexcept {
  return std::abs(sine.amplitude_rad) * angular_frequency_rad_s(sine);
}

double sine_peak_acceleration_rad_s2(const SineJoint& sine) noexcept {
  const double omega = angular_frequency_rad_s(sine);
  return std::abs(sine.amplitude_rad) * omega * omega;
}

}  // namespace mrac::planning
