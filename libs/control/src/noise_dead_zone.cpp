#include "mrac/control/noise_dead_zone.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "check.hpp"

namespace mrac::control {

Result<void> validate(const NoiseDeadZoneParams& params) {
  for (const auto& [name, value] : {std::pair{"dead_zone_sigmas", params.width_sigmas},
                                    {"p12", params.p12},
                                    {"p22", params.p22}}) {
    if (auto ok = detail::check_non_negative(name, value); !ok) {
      return ok;
    }
  }
  if (auto ok = detail::check(params.velocity_filter_smoothing > 0.0 &&
                                  params.velocity_filter_smoothing <= 1.0,
                              "velocity_filter_smoothing", params.velocity_filter_smoothing,
                              "must be in (0, 1]");
      !ok) {
    return ok;
  }
  return detail::check_positive("noise_window_s", params.noise_window_s);
}

Result<NoiseDeadZone> NoiseDeadZone::create(const NoiseDeadZoneParams& params, double period_s) {
  if (auto ok = validate(params); !ok) {
    return std::unexpected(ok.error());
  }
  if (auto ok = detail::check_positive("period_s", period_s); !ok) {
    return std::unexpected(ok.error());
  }
  const double a = params.velocity_filter_smoothing;
  const double t = period_s;
  const double variance_ratio = params.p12 * params.p12 + 2.0 * params.p12 * params.p22 * a / t +
                                params.p22 * params.p22 * 2.0 * a * a / ((2.0 - a) * t * t);
  return NoiseDeadZone(params, 1.0 - std::exp(-period_s / params.noise_window_s),
                       std::sqrt(variance_ratio));
}

void NoiseDeadZone::observe(double position_deg) noexcept {
  if (samples_ >= 3) {
    const double third_difference = position_deg - 3.0 * history_deg_[0] +
                                    3.0 * history_deg_[1] - history_deg_[2];
    third_difference_variance_ +=
        variance_smoothing_ * (third_difference * third_difference - third_difference_variance_);
  } else {
    ++samples_;
  }
  history_deg_ = {position_deg, history_deg_[0], history_deg_[1]};
}

double NoiseDeadZone::apply(double sliding_error) const noexcept {
  const double delta = width();
  return sliding_error - std::clamp(sliding_error, -delta, delta);
}

void NoiseDeadZone::reset() noexcept {
  history_deg_ = {};
  samples_ = 0;
  third_difference_variance_ = 0.0;
}

double NoiseDeadZone::position_noise_deg() const noexcept {
  return std::sqrt(third_difference_variance_ / 20.0);
}

double NoiseDeadZone::width() const noexcept {
  return params_.width_sigmas * s_per_position_noise_ * position_noise_deg();
}

}  // namespace mrac::control
