#include "mrac/control/pid.hpp"

#include <cmath>
#include <utility>

#include "check.hpp"

namespace mrac::control {

PidGains ziegler_nichols(double ultimate_gain_v_per_deg, double ultimate_period_s) noexcept {
  const double kp = 0.6 * ultimate_gain_v_per_deg;
  const double integral_time_s = ultimate_period_s / 2.0;
  const double derivative_time_s = ultimate_period_s / 8.0;
  return {.kp_v_per_deg = kp,
          .ki_v_per_deg_s = kp / integral_time_s,
          .kd_v_s_per_deg = kp * derivative_time_s};
}

Result<void> validate(const PidParams& params) {
  for (const auto& [name, value] :
       {std::pair{"kp_v_per_deg", params.gains.kp_v_per_deg},
        {"ki_v_per_deg_s", params.gains.ki_v_per_deg_s},
        {"kd_v_s_per_deg", params.gains.kd_v_s_per_deg},
        {"derivative_filter_time_constant_s", params.derivative_filter_time_constant_s}}) {
    if (auto ok = detail::check_non_negative(name, value); !ok) {
      return ok;
    }
  }
  return detail::check_positive("voltage_limit_v", params.voltage_limit_v);
}

Result<Pid> Pid::create(const PidParams& params, double period_s) {
  if (auto ok = validate(params); !ok) {
    return std::unexpected(ok.error());
  }
  if (auto ok = detail::check_positive("period_s", period_s); !ok) {
    return std::unexpected(ok.error());
  }
  Pid pid;
  pid.params_ = params;
  const double tau_s = params.derivative_filter_time_constant_s;
  pid.derivative_smoothing_ = tau_s > 0.0 ? 1.0 - std::exp(-period_s / tau_s) : 1.0;
  return pid;
}

LawOutput Pid::step(const MeasurementDeg& measurement, const SetpointDeg& setpoint,
                    double dt_s) noexcept {
  const double error_deg = setpoint.position_deg - measurement.position_deg;
  const double error_rate_deg_s = setpoint.velocity_deg_s - measurement.velocity_deg_s;
  if (!started_) {
    filtered_error_rate_deg_s_ = error_rate_deg_s;
    started_ = true;
  } else {
    filtered_error_rate_deg_s_ +=
        derivative_smoothing_ * (error_rate_deg_s - filtered_error_rate_deg_s_);
  }
  const PidGains& k = params_.gains;
  const double unclamped_v = k.kp_v_per_deg * error_deg + k.ki_v_per_deg_s * integral_deg_s_ +
                             k.kd_v_s_per_deg * filtered_error_rate_deg_s_;  // eq. (17)
  const LawOutput output = clamp_voltage(unclamped_v, params_.voltage_limit_v);
  const bool deepens_saturation = output.saturated && (unclamped_v > 0.0) == (error_deg > 0.0);
  if (!deepens_saturation) {
    integral_deg_s_ += error_deg * dt_s;
  }
  diagnostics_ = {.tracking_error_deg = error_deg};
  return output;
}

void Pid::reset() noexcept {
  integral_deg_s_ = 0.0;
  filtered_error_rate_deg_s_ = 0.0;
  started_ = false;
  diagnostics_ = {};
}

}  // namespace mrac::control
