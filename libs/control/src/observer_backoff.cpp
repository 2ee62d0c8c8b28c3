#include "mrac/control/observer_backoff.hpp"

#include <cmath>
#include <utility>

#include "check.hpp"

namespace mrac::control {
namespace {

// The band watched: above the trajectories' 0.3-0.6 rad/s and the payload's step response,
// below the sensor noise that fills the band up to the Nyquist frequency.
constexpr double kHighPassRadS = 3.0;
constexpr double kLowPassRadS = 60.0;

}  // namespace

Result<void> validate(const ObserverBackoffParams& params) {
  for (const auto& [name, value] :
       {std::pair{"disturbance_bandwidth_rad_s", params.bandwidth_rad_s},
        {"observer_min_bandwidth_rad_s", params.min_bandwidth_rad_s},
        {"observer_backoff_limit_v", params.limit_v},
        {"observer_backoff_attack_s", params.attack_s},
        {"observer_backoff_release_s", params.release_s}}) {
    if (auto ok = detail::check_positive(name, value); !ok) {
      return ok;
    }
  }
  return detail::check(params.min_bandwidth_rad_s <= params.bandwidth_rad_s,
                       "observer_min_bandwidth_rad_s", params.min_bandwidth_rad_s,
                       "must be <= disturbance_bandwidth_rad_s");
}

Result<ObserverBackoff> ObserverBackoff::create(const ObserverBackoffParams& params,
                                                double period_s) {
  if (auto ok = validate(params); !ok) {
    return std::unexpected(ok.error());
  }
  if (auto ok = detail::check_positive("period_s", period_s); !ok) {
    return std::unexpected(ok.error());
  }
  ObserverBackoff backoff;
  backoff.params_ = params;
  backoff.high_pass_smoothing_ = 1.0 - std::exp(-kHighPassRadS * period_s);
  backoff.low_pass_smoothing_ = 1.0 - std::exp(-kLowPassRadS * period_s);
  backoff.attack_smoothing_ = 1.0 - std::exp(-period_s / params.attack_s);
  backoff.release_smoothing_ = 1.0 - std::exp(-period_s / params.release_s);
  backoff.reset();
  return backoff;
}

double ObserverBackoff::update(double compensation_v) noexcept {
  if (!started_) {
    slow_compensation_v_ = compensation_v;
    smooth_compensation_v_ = compensation_v;
    started_ = true;
  }
  // Low-pass, then two first-order high-pass stages: the trajectory's gravity swing at
  // 0.63 rad/s passes at (0.63/3)² ≈ 4%.
  smooth_compensation_v_ += low_pass_smoothing_ * (compensation_v - smooth_compensation_v_);
  slow_compensation_v_ += high_pass_smoothing_ * (smooth_compensation_v_ - slow_compensation_v_);
  const double once_v = smooth_compensation_v_ - slow_compensation_v_;
  slow_once_v_ += high_pass_smoothing_ * (once_v - slow_once_v_);
  const double fast_v = once_v - slow_once_v_;
  const double power = fast_v * fast_v;
  power_v2_ += (power > power_v2_ ? attack_smoothing_ : release_smoothing_) * (power - power_v2_);
  const double limit_v = params_.limit_v;
  bandwidth_rad_s_ = params_.min_bandwidth_rad_s +
                     (params_.bandwidth_rad_s - params_.min_bandwidth_rad_s) /
                         (1.0 + power_v2_ / (limit_v * limit_v));
  return bandwidth_rad_s_;
}

double ObserverBackoff::oscillation_v() const noexcept { return std::sqrt(power_v2_); }

void ObserverBackoff::reset() noexcept {
  slow_compensation_v_ = 0.0;
  smooth_compensation_v_ = 0.0;
  slow_once_v_ = 0.0;
  power_v2_ = 0.0;
  bandwidth_rad_s_ = params_.bandwidth_rad_s;
  started_ = false;
}

}  // namespace mrac::control
