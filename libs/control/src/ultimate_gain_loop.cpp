#include "mrac/control/ultimate_gain_loop.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "check.hpp"

namespace mrac::control {

Result<void> validate(const UltimateGainLoopParams& params) {
  if (auto ok = detail::check(params.gain_fraction >= 0.0 && params.gain_fraction <= 1.0,
                              "loop_from_ultimate_gain.gain_fraction", params.gain_fraction,
                              "must be in [0, 1] (0 = off)");
      !ok) {
    return ok;
  }
  if (!params.on()) {
    return {};
  }
  for (const auto& [name, value] :
       {std::pair{"loop_from_ultimate_gain.max_bandwidth_fraction", params.max_bandwidth_fraction},
        {"loop_from_ultimate_gain.max_gain_fraction", params.max_gain_fraction},
        {"loop_from_ultimate_gain.velocity_gain_fraction", params.velocity_gain_fraction}}) {
    if (auto ok = detail::check(value >= 0.0 && value <= 1.0, name, value, "must be in [0, 1]");
        !ok) {
      return ok;
    }
  }
  if (auto ok = detail::check(params.max_bandwidth_fraction > 0.0,
                              "loop_from_ultimate_gain.max_bandwidth_fraction",
                              params.max_bandwidth_fraction, "must be > 0 while the rule is on");
      !ok) {
    return ok;
  }
  if (auto ok =
          detail::check_non_negative("loop_from_ultimate_gain.damping_ratio", params.damping_ratio);
      !ok) {
    return ok;
  }
  if (!params.measured) {
    return fail(
        "loop_from_ultimate_gain: gain_fraction is on but no measurement is given "
        "(measured_ultimate_gain_v_per_deg and measured_ultimate_period_s, from mrac-zn-tune)");
  }
  if (auto ok = detail::check_positive("loop_from_ultimate_gain.measured_ultimate_gain_v_per_deg",
                                       params.measured->gain_v_per_deg);
      !ok) {
    return ok;
  }
  return detail::check_positive("loop_from_ultimate_gain.measured_ultimate_period_s",
                                params.measured->period_s);
}

ReferenceModelParams reference_model_from_ultimate_gain(
    const UltimateGainLoopParams& params, const NominalJointModel& nominal,
    const ReferenceModelParams& configured) noexcept {
  if (!params.on() || !params.measured) {
    return configured;
  }
  const double ku = params.measured->gain_v_per_deg;
  const double tu = params.measured->period_s;
  const double k0 = nominal.gain_deg_s2_per_v;
  const double max_wn = params.max_bandwidth_fraction * 2.0 * std::numbers::pi / tu;
  const double wn = std::min(std::sqrt(params.gain_fraction * ku * k0), max_wn);
  const double xi = params.damping_ratio > 0.0 ? params.damping_ratio : configured.damping_ratio;
  // 2ξωn ≥ a0: k2 = (a0 − 2ξωn)/K0 ≤ 0, no positive velocity feedback to arrive late.
  return {.natural_frequency_rad_s = wn,
          .damping_ratio = std::max(xi, nominal.damping_per_s / (2.0 * wn)),
          .hold = configured.hold};
}

GainBounds ultimate_gain_box(const UltimateGainLoopParams& params, const NominalJointModel& nominal,
                             const ReferenceModelParams& reference) noexcept {
  const AdaptiveGains ideal =
      ideal_gains(nominal.gain_deg_s2_per_v, nominal.damping_per_s,
                  reference.natural_frequency_rad_s, reference.damping_ratio);
  const double ku = params.measured ? params.measured->gain_v_per_deg : 0.0;
  const double tu = params.measured ? params.measured->period_s : 0.0;
  const double largest_k1 = params.max_gain_fraction * ku;
  const double k2_width = params.velocity_gain_fraction * ku * tu / (2.0 * std::numbers::pi);
  return {.min = {.k1_v_per_deg =
                      std::min(std::max(4.0 * ideal.k1_v_per_deg, -largest_k1), ideal.k1_v_per_deg),
                  .k2_v_s_per_deg = ideal.k2_v_s_per_deg - k2_width,
                  .phi_v_per_deg = 0.25 * ideal.phi_v_per_deg},
          .max = {.k1_v_per_deg = 0.25 * ideal.k1_v_per_deg,
                  .k2_v_s_per_deg = ideal.k2_v_s_per_deg + k2_width,
                  .phi_v_per_deg = 4.0 * ideal.phi_v_per_deg}};
}

}  // namespace mrac::control
