#include "mrac/control/tde_ntsm.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "check.hpp"

namespace mrac::control {

double signed_power(double x, double p) noexcept {
  return std::copysign(std::pow(std::abs(x), p), x);
}

Result<void> validate(const TdeNtsmParams& params) {
  for (const auto& [name, value] : {std::pair{"inertia_v_s2_per_deg", params.inertia_v_s2_per_deg},
                                    {"surface_gain_c", params.surface_gain_c},
                                    {"boundary_layer_deg", params.boundary_layer_deg},
                                    {"voltage_limit_v", params.voltage_limit_v}}) {
    if (auto ok = detail::check_positive(name, value); !ok) {
      return ok;
    }
  }
  if (auto ok = detail::check_non_negative("switching_gain_deg_s2", params.switching_gain_deg_s2);
      !ok) {
    return ok;
  }
  for (const auto& [name, value] :
       {std::pair{"exponent_a", params.exponent_a}, {"exponent_b", params.exponent_b}}) {
    if (auto ok = detail::check(value > 0 && value % 2 == 1, name, value,
                                "must be a positive odd integer");
        !ok) {
      return ok;
    }
  }
  const int a = params.exponent_a;
  const int b = params.exponent_b;
  return detail::check(b < a && a < 2 * b, "exponent_a/exponent_b", static_cast<double>(a) / b,
                       "must lie in (1, 2)");
}

Result<TdeNtsm> TdeNtsm::create(const TdeNtsmParams& params, double period_s) {
  if (auto ok = validate(params); !ok) {
    return std::unexpected(ok.error());
  }
  if (auto ok = detail::check_positive("period_s", period_s); !ok) {
    return std::unexpected(ok.error());
  }
  TdeNtsm law;
  law.params_ = params;
  law.ratio_ = static_cast<double>(params.exponent_a) / params.exponent_b;
  return law;
}

LawOutput TdeNtsm::step(const MeasurementDeg& measurement, const SetpointDeg& setpoint,
                        double dt_s) noexcept {
  const TdeNtsmParams& p = params_;
  const double error_deg = setpoint.position_deg - measurement.position_deg;
  const double error_rate_deg_s = setpoint.velocity_deg_s - measurement.velocity_deg_s;
  sliding_variable_ = error_deg + p.surface_gain_c * signed_power(error_rate_deg_s, ratio_);

  double time_delay_v = 0.0;
  if (started_) {
    const double previous_acceleration_deg_s2 =
        (measurement.velocity_deg_s - previous_velocity_deg_s_) / dt_s;
    time_delay_v = previous_command_v_ - p.inertia_v_s2_per_deg * previous_acceleration_deg_s2;
  }
  const double switching = std::clamp(sliding_variable_ / p.boundary_layer_deg, -1.0, 1.0);
  const double desired_acceleration_deg_s2 =
      setpoint.acceleration_deg_s2 +
      (1.0 / (ratio_ * p.surface_gain_c)) * signed_power(error_rate_deg_s, 2.0 - ratio_) +
      p.switching_gain_deg_s2 * switching;
  const LawOutput output =
      clamp_voltage(time_delay_v + p.inertia_v_s2_per_deg * desired_acceleration_deg_s2,
                    p.voltage_limit_v);  // eq. (18)

  previous_command_v_ = output.voltage_v;
  previous_velocity_deg_s_ = measurement.velocity_deg_s;
  started_ = true;
  diagnostics_ = {.disturbance_estimate = time_delay_v, .tracking_error_deg = error_deg};
  return output;
}

void TdeNtsm::reset() noexcept {
  previous_command_v_ = 0.0;
  previous_velocity_deg_s_ = 0.0;
  sliding_variable_ = 0.0;
  started_ = false;
  diagnostics_ = {};
}

}  // namespace mrac::control
