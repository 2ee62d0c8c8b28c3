#include "mrac/control/disturbance_observer.hpp"

#include <cmath>

#include "check.hpp"

namespace mrac::control {

Result<void> validate(const DisturbanceObserverParams& params) {
  if (auto ok =
          detail::check_positive("nominal_gain_deg_s2_per_v", params.nominal.gain_deg_s2_per_v);
      !ok) {
    return ok;
  }
  if (auto ok = detail::check_finite("nominal_damping_per_s", params.nominal.damping_per_s); !ok) {
    return ok;
  }
  return detail::check_positive("disturbance_bandwidth_rad_s", params.bandwidth_rad_s);
}

Result<DisturbanceObserver> DisturbanceObserver::create(const DisturbanceObserverParams& params,
                                                        double period_s) {
  if (auto ok = validate(params); !ok) {
    return std::unexpected(ok.error());
  }
  if (auto ok = detail::check_positive("period_s", period_s); !ok) {
    return std::unexpected(ok.error());
  }
  DisturbanceObserver observer;
  observer.params_ = params;
  observer.smoothing_ = 1.0 - std::exp(-params.bandwidth_rad_s * period_s);
  observer.configured_smoothing_ = observer.smoothing_;
  return observer;
}

double DisturbanceObserver::update(double velocity_deg_s, double dt_s) noexcept {
  if (samples_ > 0 && commands_ > 0) {
    const double u_average = commands_ > 1 ? 0.5 * (command_v_[0] + command_v_[1]) : command_v_[0];
    const double raw =
        (velocity_deg_s - previous_velocity_deg_s_) / dt_s +
        params_.nominal.damping_per_s * 0.5 * (velocity_deg_s + previous_velocity_deg_s_) -
        params_.nominal.gain_deg_s2_per_v * u_average;
    estimate_deg_s2_ += smoothing_ * (raw - estimate_deg_s2_);
  }
  previous_velocity_deg_s_ = velocity_deg_s;
  samples_ = samples_ < 2 ? samples_ + 1 : 2;
  return estimate_deg_s2();
}

void DisturbanceObserver::record_command(double voltage_v) noexcept {
  command_v_[1] = command_v_[0];
  command_v_[0] = voltage_v;
  commands_ = commands_ < 2 ? commands_ + 1 : 2;
}

void DisturbanceObserver::correct_last_command(double applied_voltage_v) noexcept {
  if (commands_ == 0) {
    record_command(applied_voltage_v);
    return;
  }
  command_v_[0] = applied_voltage_v;
}

void DisturbanceObserver::set_bandwidth(double bandwidth_rad_s, double dt_s) noexcept {
  smoothing_ = 1.0 - std::exp(-bandwidth_rad_s * dt_s);
}

void DisturbanceObserver::reset() noexcept {
  smoothing_ = configured_smoothing_;
  estimate_deg_s2_ = 0.0;
  previous_velocity_deg_s_ = 0.0;
  command_v_ = {};
  samples_ = 0;
  commands_ = 0;
}

}  // namespace mrac::control
