#include "mrac/control/mrac.hpp"

#include "check.hpp"

namespace mrac::control {

Result<void> validate(const MracParams& params) {
  if (auto ok = validate(params.reference_model); !ok) {
    return prefix(ok.error(), "reference_model");
  }
  if (auto ok =
          detail::check_positive("nominal_gain_deg_s2_per_v", params.nominal.gain_deg_s2_per_v);
      !ok) {
    return ok;
  }
  if (auto ok = detail::check_finite("nominal_damping_per_s", params.nominal.damping_per_s); !ok) {
    return ok;
  }
  if (auto ok = detail::check_finite("nominal_gravity_stiffness_per_s2",
                                     params.nominal.gravity_stiffness_per_s2);
      !ok) {
    return ok;
  }
  if (auto ok = validate(params.adaptation); !ok) {
    return ok;
  }
  if (auto ok = detail::check_positive("voltage_limit_v", params.voltage_limit_v); !ok) {
    return ok;
  }
  // The projection box must hold the initial gains.
  if (auto adaptation = GainAdaptation::create(params.adaptation, initial_gains(params));
      !adaptation) {
    return std::unexpected(adaptation.error());
  }
  return {};
}

AdaptiveGains initial_gains(const MracParams& params) noexcept {
  if (params.adaptation.initial_gains == InitialGains::kZero) {
    return {};
  }
  const AdaptiveGains nominal = ideal_gains(
      params.nominal, params.reference_model.natural_frequency_rad_s,
      params.reference_model.damping_ratio);
  const double scale = params.adaptation.initial_gain_scale;
  return {.k1_v_per_deg = scale * nominal.k1_v_per_deg,
          .k2_v_s_per_deg = scale * nominal.k2_v_s_per_deg,
          .phi_v_per_deg = scale * nominal.phi_v_per_deg};
}

Result<Mrac> Mrac::create(const MracParams& params, double period_s) {
  if (auto ok = validate(params); !ok) {
    return std::unexpected(ok.error());
  }
  auto reference = ReferenceModel::create(params.reference_model, period_s);
  if (!reference) {
    return std::unexpected(reference.error());
  }
  auto adaptation = GainAdaptation::create(params.adaptation, initial_gains(params));
  if (!adaptation) {
    return std::unexpected(adaptation.error());
  }
  return Mrac(params, *reference, *adaptation);
}

Mrac::Tracking Mrac::track(const MeasurementDeg& measurement,
                           const SetpointDeg& setpoint) noexcept {
  const ReferenceModelParams& model = params_.reference_model;
  const double r =
      inverse_reference_input(setpoint, model.natural_frequency_rad_s, model.damping_ratio);
  const Eigen::Vector2d x{measurement.position_deg, measurement.velocity_deg_s};
  const bool restarted = !started_;
  if (restarted) {
    reference_.reset(x, r);
    started_ = true;
  } else {
    reference_.step(r);
  }
  return {.x = x,
          .r = r,
          .error = x - reference_.state(),  // eq. (10)
          .regressor = Eigen::Vector3d{x(0), x(1), r},
          .restarted = restarted};
}

void Mrac::record(const MeasurementDeg& measurement, const SetpointDeg& setpoint,
                  double disturbance_estimate_v) noexcept {
  const AdaptiveGains gains = adaptation_.gains();
  diagnostics_ = {.k1 = gains.k1_v_per_deg,
                  .k2 = gains.k2_v_s_per_deg,
                  .phi = gains.phi_v_per_deg,
                  .disturbance_estimate = disturbance_estimate_v,
                  .reference_position_deg = reference_.state()(0),
                  .reference_velocity_deg_s = reference_.state()(1),
                  .tracking_error_deg = setpoint.position_deg - measurement.position_deg};
}

LawOutput Mrac::step(const MeasurementDeg& measurement, const SetpointDeg& setpoint,
                     double dt_s) noexcept {
  const Tracking tracking = track(measurement, setpoint);
  const LawOutput output = clamp_voltage(command_v(tracking), params_.voltage_limit_v);  // eq. (9)
  adapt(sliding_error(tracking.error), tracking.regressor, dt_s, output.saturated);
  record(measurement, setpoint, 0.0);
  return output;
}

void Mrac::reset() noexcept {
  adaptation_.reset();
  started_ = false;
  diagnostics_ = {};
}

AdaptedState Mrac::adapted_state() const noexcept {
  return {
      .gains = adaptation_.gains(), .disturbance_estimate_deg_s2 = 0.0, .model = params_.nominal};
}

void Mrac::restore(const AdaptedState& state) noexcept {
  reset();
  adaptation_.set_gains(state.gains);
}

NominalJointModel Mrac::adapted_against() const noexcept { return params_.nominal; }

}  // namespace mrac::control
