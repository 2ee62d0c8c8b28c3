#include "mrac/control/mrac_dr.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "check.hpp"

namespace mrac::control {
namespace {

DisturbanceObserverParams observer_params(const MracDrParams& params) {
  return {.nominal = params.mrac.nominal, .bandwidth_rad_s = params.disturbance_bandwidth_rad_s};
}

}  // namespace

Result<void> validate(const MracDrParams& params) {
  if (auto ok = validate(params.mrac); !ok) {
    return ok;
  }
  if (auto ok = validate(observer_params(params)); !ok) {
    return ok;
  }
  for (const auto& [name, value] :
       {std::pair{"disturbance_limit_v", params.disturbance_limit_v},
        {"adaptation_filter_time_constant_s", params.adaptation_filter_time_constant_s}}) {
    if (auto ok = detail::check_non_negative(name, value); !ok) {
      return ok;
    }
  }
  return {};
}

Result<MracDr> MracDr::create(const MracDrParams& params, double period_s) {
  if (auto ok = validate(params); !ok) {
    return std::unexpected(ok.error());
  }
  auto reference = ReferenceModel::create(params.mrac.reference_model, period_s);
  if (!reference) {
    return std::unexpected(reference.error());
  }
  auto adaptation = GainAdaptation::create(params.mrac.adaptation, initial_gains(params.mrac));
  if (!adaptation) {
    return std::unexpected(adaptation.error());
  }
  auto observer = DisturbanceObserver::create(observer_params(params), period_s);
  if (!observer) {
    return std::unexpected(observer.error());
  }
  const double tau_s = params.adaptation_filter_time_constant_s;
  const double smoothing = tau_s > 0.0 ? 1.0 - std::exp(-period_s / tau_s) : 1.0;
  return MracDr(params, *reference, *adaptation, *observer, smoothing);
}

LawOutput MracDr::step(const JointMeasurement& measurement, const JointSetpoint& setpoint,
                       double dt_s) noexcept {
  const ReferenceModelParams& model = params_.mrac.reference_model;
  const double r =
      inverse_reference_input(setpoint, model.natural_frequency_rad_s, model.damping_ratio);
  const Eigen::Vector2d x{measurement.position_deg, measurement.velocity_deg_s};
  if (!started_) {
    reference_.reset(x, r);
    filtered_velocity_deg_s_ = x(1);
    filtered_velocity_error_deg_s_ = 0.0;
    started_ = true;
  } else {
    reference_.step(r);
  }
  const Eigen::Vector2d error = x - reference_.state();  // eq. (10)
  filtered_velocity_deg_s_ += filter_smoothing_ * (x(1) - filtered_velocity_deg_s_);
  filtered_velocity_error_deg_s_ += filter_smoothing_ * (error(1) - filtered_velocity_error_deg_s_);

  const double disturbance_deg_s2 = observer_.update(measurement.velocity_deg_s, dt_s);
  const double limit_v = params_.disturbance_limit_v;
  const double rejection_v =
      std::clamp(-disturbance_deg_s2 / params_.mrac.nominal.gain_deg_s2_per_v, -limit_v, limit_v);
  const Eigen::Vector3d regressor{x(0), x(1), r};
  const LawOutput output = clamp_voltage(adaptation_.command_v(regressor) + rejection_v,
                                         params_.mrac.voltage_limit_v);  // eq. (9) + rejection
  observer_.record_command(output.voltage_v);

  const double sliding_error =
      adaptation_.sliding_error(Eigen::Vector2d{error(0), filtered_velocity_error_deg_s_});
  adaptation_.adapt(sliding_error, Eigen::Vector3d{x(0), filtered_velocity_deg_s_, r}, dt_s,
                    output.saturated);  // eq. (12) on filtered velocities

  const AdaptiveGains gains = adaptation_.gains();
  diagnostics_ = {.k1 = gains.k1_v_per_deg,
                  .k2 = gains.k2_v_s_per_deg,
                  .phi = gains.phi_v_per_deg,
                  .disturbance_estimate = rejection_v,
                  .reference_position_deg = reference_.state()(0),
                  .reference_velocity_deg_s = reference_.state()(1),
                  .tracking_error_deg = setpoint.position_deg - measurement.position_deg};
  return output;
}

void MracDr::reset() noexcept {
  adaptation_.reset();
  observer_.reset();
  started_ = false;
  diagnostics_ = {};
}

}  // namespace mrac::control
