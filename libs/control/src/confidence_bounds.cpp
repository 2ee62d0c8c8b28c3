#include "mrac/control/confidence_bounds.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace mrac::control {

GainBounds confidence_bounds(const NominalJointModel& nominal, double gain_stderr_deg_s2_per_v,
                             double damping_stderr_per_s, const ReferenceModelParams& reference,
                             const ConfidenceBoxParams& box) noexcept {
  const auto half_width = [&](double value, double stderr_value) {
    return std::max(box.sigmas * stderr_value, box.min_relative_width * std::abs(value));
  };
  const double k0 = nominal.gain_deg_s2_per_v;
  const double k_width = half_width(k0, gain_stderr_deg_s2_per_v);
  const std::array<double, 2> gains{std::max(k0 - k_width, 0.1 * k0), k0 + k_width};
  const double a0 = nominal.damping_per_s;
  const double a_width = half_width(a0, damping_stderr_per_s);
  const std::array<double, 2> dampings{a0 - a_width, a0 + a_width};
  const double g0 = nominal.gravity_stiffness_per_s2;
  const std::array<double, 2> stiffnesses{std::min(0.0, 2.0 * g0), std::max(0.0, 2.0 * g0)};

  // Each ideal gain is monotonic in every parameter, so its extremes lie at the corners.
  GainBounds bounds{.min = {1e300, 1e300, 1e300}, .max = {-1e300, -1e300, -1e300}};
  for (double k : gains) {
    for (double a : dampings) {
      for (double g : stiffnesses) {
        const AdaptiveGains corner =
            ideal_gains({k, a, g}, reference.natural_frequency_rad_s, reference.damping_ratio);
        bounds.min.k1_v_per_deg = std::min(bounds.min.k1_v_per_deg, corner.k1_v_per_deg);
        bounds.max.k1_v_per_deg = std::max(bounds.max.k1_v_per_deg, corner.k1_v_per_deg);
        bounds.min.k2_v_s_per_deg = std::min(bounds.min.k2_v_s_per_deg, corner.k2_v_s_per_deg);
        bounds.max.k2_v_s_per_deg = std::max(bounds.max.k2_v_s_per_deg, corner.k2_v_s_per_deg);
        bounds.min.phi_v_per_deg = std::min(bounds.min.phi_v_per_deg, corner.phi_v_per_deg);
        bounds.max.phi_v_per_deg = std::max(bounds.max.phi_v_per_deg, corner.phi_v_per_deg);
      }
    }
  }
  return bounds;
}

}  // namespace mrac::control
