#pragma once
// Test helper: sample one joint's setpoints at a fixed rate and measure what the controllers
// would see: peaks, finite-difference jerk and the largest acceleration step between cycles.
#include <algorithm>
#include <cmath>
#include <functional>

#include "mrac/planning/types.hpp"

namespace mrac::planning::test {

inline constexpr double kRate1kHz_s = 1e-3;

struct SampledPeaks {
  double velocity_rad_s = 0.0;
  double acceleration_rad_s2 = 0.0;
  double jerk_rad_s3 = 0.0;  // |Δa|/dt between consecutive samples
  /// Largest |v − Δp/dt| and |a − Δv/dt| with central differences, relative to the peaks.
  double velocity_mismatch = 0.0;
  double acceleration_mismatch = 0.0;
};

/// Samples `f` on [t0, t1] every `dt_s`.
inline SampledPeaks sample_peaks(const std::function<Setpoint(double)>& f, double t0_s, double t1_s,
                                 double dt_s = kRate1kHz_s) {
  SampledPeaks peaks;
  Setpoint previous = f(t0_s);
  for (double t = t0_s + dt_s; t <= t1_s + 1e-12; t += dt_s) {
    const Setpoint now = f(t);
    peaks.velocity_rad_s = std::max(peaks.velocity_rad_s, std::abs(now.velocity_rad_s));
    peaks.acceleration_rad_s2 =
        std::max(peaks.acceleration_rad_s2, std::abs(now.acceleration_rad_s2));
    peaks.jerk_rad_s3 = std::max(
        peaks.jerk_rad_s3, std::abs(now.acceleration_rad_s2 - previous.acceleration_rad_s2) / dt_s);
    previous = now;
  }
  // Central differences with a small step, away from the sample grid.
  const double h = 1e-6;
  for (double t = t0_s + 2 * h; t <= t1_s - 2 * h; t += dt_s * 0.731) {
    const Setpoint before = f(t - h);
    const Setpoint now = f(t);
    const Setpoint after = f(t + h);
    peaks.velocity_mismatch = std::max(
        peaks.velocity_mismatch,
        std::abs(now.velocity_rad_s - (after.position_rad - before.position_rad) / (2 * h)));
    peaks.acceleration_mismatch =
        std::max(peaks.acceleration_mismatch,
                 std::abs(now.acceleration_rad_s2 -
                          (after.velocity_rad_s - before.velocity_rad_s) / (2 * h)));
  }
  return peaks;
}

}  // namespace mrac::planning::test
