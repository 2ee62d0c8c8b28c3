#include "mrac/control/disturbance_observer.hpp"

#include <cmath>
#include <string>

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
  if (auto ok = detail::check_positive("disturbance_bandwidth_rad_s", params.bandwidth_rad_s);
      !ok) {
    return ok;
  }
  return detail::check_non_negative("observer_command_delay_s", params.command_delay_s);
}

Result<DisturbanceObserver> DisturbanceObserver::create(const DisturbanceObserverParams& params,
                                                        double period_s) {
  if (auto ok = validate(params); !ok) {
    return std::unexpected(ok.error());
  }
  if (auto ok = detail::check_positive("period_s", period_s); !ok) {
    return std::unexpected(ok.error());
  }
  const double delay_periods = params.command_delay_s / period_s;
  if (auto ok = detail::check(
          delay_periods <= kMaxCommandDelayPeriods, "observer_command_delay_s",
          params.command_delay_s,
          "must be at most " + std::to_string(kMaxCommandDelayPeriods) + " control periods");
      !ok) {
    return std::unexpected(ok.error());
  }
  DisturbanceObserver observer;
  observer.params_ = params;
  observer.delay_periods_ = delay_periods;
  observer.smoothing_ = 1.0 - std::exp(-params.bandwidth_rad_s * period_s);
  observer.configured_smoothing_ = observer.smoothing_;
  return observer;
}

double DisturbanceObserver::command_at(double lag) const noexcept {
  const int whole = static_cast<int>(lag);  // lag >= 1
  const double fraction = lag - whole;
  auto at = [this](int back) {  // back = 1: the newest
    return back <= commands_
               ? command_v_[static_cast<std::size_t>((newest_ - back + 1 + kHistory) % kHistory)]
               : 0.0;
  };
  return fraction > 0.0 ? (1.0 - fraction) * at(whole) + fraction * at(whole + 1) : at(whole);
}

double DisturbanceObserver::update(double velocity_deg_s, double dt_s) noexcept {
  if (samples_ > 0 && commands_ > 0) {
    // With no delay and a single command so far, that command alone (the joint's first cycle).
    const double u_average =
        delay_periods_ == 0.0 && commands_ == 1
            ? command_at(1.0)
            : 0.5 * (command_at(1.0 + delay_periods_) + command_at(2.0 + delay_periods_));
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
  newest_ = (newest_ + 1) % kHistory;
  command_v_[static_cast<std::size_t>(newest_)] = voltage_v;
  commands_ = commands_ < kHistory ? commands_ + 1 : kHistory;
}

void DisturbanceObserver::correct_last_command(double applied_voltage_v) noexcept {
  if (commands_ == 0) {
    record_command(applied_voltage_v);
    return;
  }
  command_v_[static_cast<std::size_t>(newest_)] = applied_voltage_v;
}

void DisturbanceObserver::set_bandwidth(double bandwidth_rad_s, double dt_s) noexcept {
  smoothing_ = 1.0 - std::exp(-bandwidth_rad_s * dt_s);
}

void DisturbanceObserver::reset() noexcept {
  smoothing_ = configured_smoothing_;
  estimate_deg_s2_ = 0.0;
  previous_velocity_deg_s_ = 0.0;
  command_v_ = {};
  newest_ = 0;
  samples_ = 0;
  commands_ = 0;
}

}  // namespace mrac::control
