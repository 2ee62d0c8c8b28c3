#include "mrac/control/mrac_dr.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "check.hpp"

namespace mrac::control {
namespace {

DisturbanceObserverParams observer_params(const MracDrParams& params) {
  return {.nominal = params.mrac.nominal,
          .bandwidth_rad_s = params.disturbance_bandwidth_rad_s,
          .command_delay_s = params.observer_command_delay_s};
}

// The loop from the ultimate gain brings its own box.
bool confidence_projection_on(const MracDrParams& params) noexcept {
  return !params.loop_from_ultimate_gain.on() && params.confidence_box.sigmas > 0.0 &&
         params.confidence.gain_stderr_deg_s2_per_v && params.confidence.damping_stderr_per_s;
}

// With the back-off off, parameters that validate; it is then never stepped.
ObserverBackoffParams backoff_params(const MracDrParams& params) {
  const bool on = params.observer_backoff_limit_v > 0.0;
  const double bandwidth = params.disturbance_bandwidth_rad_s;
  return {.bandwidth_rad_s = bandwidth,
          .min_bandwidth_rad_s = on ? params.observer_min_bandwidth_rad_s : bandwidth,
          .limit_v = on ? params.observer_backoff_limit_v : 1.0};
}

}  // namespace

MracDrParams resolved(const MracDrParams& params) noexcept {
  if (!params.loop_from_ultimate_gain.on()) {
    return params;
  }
  MracDrParams out = params;
  const ReferenceModelParams& configured = params.mrac.reference_model;
  out.mrac.reference_model = reference_model_from_ultimate_gain(params.loop_from_ultimate_gain,
                                                                params.mrac.nominal, configured);
  out.mrac.adaptation.projection = ultimate_gain_box(params.loop_from_ultimate_gain,
                                                     params.mrac.nominal, out.mrac.reference_model);
  return out;
}

MracParams adapted_model(const MracDrParams& unresolved) noexcept {
  const MracDrParams params = resolved(unresolved);
  MracParams mrac = params.mrac;
  if (params.disturbance_limit_v > 0.0) {
    mrac.nominal.gravity_stiffness_per_s2 = 0.0;
  }
  return mrac;
}

Result<void> validate(const MracDrParams& unresolved) {
  if (auto ok = validate(unresolved.loop_from_ultimate_gain); !ok) {
    return ok;
  }
  const MracDrParams params = resolved(unresolved);
  // A confidence box replaces the configured one, and the start is moved into it.
  MracParams mrac = adapted_model(params);
  if (confidence_projection_on(params)) {
    mrac.adaptation.projection = std::nullopt;
  }
  if (auto ok = validate(mrac); !ok) {
    return ok;
  }
  if (auto ok = validate(observer_params(params)); !ok) {
    return ok;
  }
  if (params.observer_backoff_limit_v > 0.0) {
    if (auto ok = validate(backoff_params(params)); !ok) {
      return ok;
    }
  }
  if (params.loop_guard.trip_error_deg != 0.0) {
    if (auto ok = validate(params.loop_guard); !ok) {
      return ok;
    }
  }
  for (const auto& [name, value] :
       {std::pair{"disturbance_limit_v", params.disturbance_limit_v},
        {"adaptation_filter_time_constant_s", params.adaptation_filter_time_constant_s},
        {"dead_zone_sigmas", params.dead_zone_sigmas},
        {"observer_backoff_limit_v", params.observer_backoff_limit_v},
        {"projection_confidence_sigmas", params.confidence_box.sigmas},
        {"projection_min_relative_width", params.confidence_box.min_relative_width}}) {
    if (auto ok = detail::check_non_negative(name, value); !ok) {
      return ok;
    }
  }
  return {};
}

std::optional<GainBounds> effective_projection(const MracDrParams& unresolved) noexcept {
  const MracDrParams params = resolved(unresolved);
  const NominalModelConfidence& confidence = params.confidence;
  if (confidence_projection_on(params)) {
    return confidence_bounds(adapted_model(params).nominal, *confidence.gain_stderr_deg_s2_per_v,
                             *confidence.damping_stderr_per_s, params.mrac.reference_model,
                             params.confidence_box);
  }
  return params.mrac.adaptation.projection;
}

Result<MracDr> MracDr::create(const MracDrParams& unresolved, double period_s) {
  if (auto ok = validate(unresolved); !ok) {
    return std::unexpected(ok.error());
  }
  const MracDrParams params = resolved(unresolved);
  auto reference = ReferenceModel::create(params.mrac.reference_model, period_s);
  if (!reference) {
    return std::unexpected(reference.error());
  }
  AdaptationParams adaptation_params = params.mrac.adaptation;
  adaptation_params.projection = effective_projection(params);
  const MracParams model = adapted_model(params);
  AdaptiveGains start = initial_gains(model);
  if (const auto& box = adaptation_params.projection) {
    start.k1_v_per_deg = std::clamp(start.k1_v_per_deg, box->min.k1_v_per_deg, box->max.k1_v_per_deg);
    start.k2_v_s_per_deg =
        std::clamp(start.k2_v_s_per_deg, box->min.k2_v_s_per_deg, box->max.k2_v_s_per_deg);
    start.phi_v_per_deg = std::clamp(start.phi_v_per_deg, box->min.phi_v_per_deg, box->max.phi_v_per_deg);
  }
  // The leakage pulls towards the nominal model's gains, not towards a poor start.
  const AdaptiveGains prior =
      ideal_gains(model.nominal, model.reference_model.natural_frequency_rad_s,
                  model.reference_model.damping_ratio);
  auto adaptation = GainAdaptation::create(adaptation_params, start, prior);
  if (!adaptation) {
    return std::unexpected(adaptation.error());
  }
  auto observer = DisturbanceObserver::create(observer_params(params), period_s);
  if (!observer) {
    return std::unexpected(observer.error());
  }
  const double tau_s = params.adaptation_filter_time_constant_s;
  const double smoothing = tau_s > 0.0 ? 1.0 - std::exp(-period_s / tau_s) : 1.0;
  auto dead_zone = NoiseDeadZone::create({.width_sigmas = params.dead_zone_sigmas,
                                          .p12 = params.mrac.adaptation.p12,
                                          .p22 = params.mrac.adaptation.p22,
                                          .velocity_filter_smoothing = smoothing},
                                         period_s);
  if (!dead_zone) {
    return std::unexpected(dead_zone.error());
  }
  auto backoff = ObserverBackoff::create(backoff_params(params), period_s);
  if (!backoff) {
    return std::unexpected(backoff.error());
  }
  auto guard = LoopGuard::create(params.loop_guard, period_s);
  if (!guard) {
    return std::unexpected(guard.error());
  }
  return MracDr(params, Mrac::from_parts(params.mrac, *reference, *adaptation), *observer,
                *dead_zone, *backoff, *guard, smoothing);
}

LawOutput MracDr::step(const MeasurementDeg& measurement, const SetpointDeg& setpoint,
                       double dt_s) noexcept {
  const Mrac::Tracking tracking = mrac_.track(measurement, setpoint);  // r, xm, e = x − xm
  const Eigen::Vector2d& x = tracking.x;
  if (tracking.restarted) {
    filtered_velocity_deg_s_ = x(1);
    filtered_velocity_error_deg_s_ = 0.0;
  }
  filtered_velocity_deg_s_ += filter_smoothing_ * (x(1) - filtered_velocity_deg_s_);
  filtered_velocity_error_deg_s_ +=
      filter_smoothing_ * (tracking.error(1) - filtered_velocity_error_deg_s_);

  const double disturbance_deg_s2 = observer_.update(measurement.velocity_deg_s, dt_s);
  const double limit_v = params_.disturbance_limit_v;
  const double rejection_v =
      std::clamp(-disturbance_deg_s2 / params_.mrac.nominal.gain_deg_s2_per_v, -limit_v, limit_v);
  if (params_.observer_backoff_limit_v > 0.0) {
    observer_.set_bandwidth(backoff_.update(rejection_v), dt_s);
  }
  const double command_v =
      guard_.step(measurement, setpoint, tracking.error(0), mrac_.command_v(tracking) + rejection_v,
                  dt_s);  // eq. (9) + rejection
  const LawOutput output = clamp_voltage(command_v, params_.mrac.voltage_limit_v);
  observer_.record_command(output.voltage_v);

  dead_zone_.observe(measurement.position_deg);
  const double sliding_error = dead_zone_.apply(
      mrac_.sliding_error(Eigen::Vector2d{tracking.error(0), filtered_velocity_error_deg_s_}));
  // Frozen while the loop guard's fallback is applied: this law's command is not.
  if ((params_.dead_zone_sigmas <= 0.0 || sliding_error != 0.0) &&
      guard_.fallback_weight() == 0.0) {
    mrac_.adapt(sliding_error, Eigen::Vector3d{x(0), filtered_velocity_deg_s_, tracking.r}, dt_s,
                output.saturated);  // eq. (12) on filtered velocities
  }
  mrac_.record(measurement, setpoint, rejection_v);
  return output;
}

void MracDr::reset() noexcept {
  mrac_.reset();
  observer_.reset();
  dead_zone_.reset();
  backoff_.reset();
  guard_.reset();
}

AdaptedState MracDr::adapted_state() const noexcept {
  return {.gains = mrac_.gains(),
          .disturbance_estimate_deg_s2 = observer_.estimate_deg_s2(),
          .model = params_.mrac.nominal};
}

void MracDr::restore(const AdaptedState& state) noexcept {
  reset();
  mrac_.restore(state);  // the gains, projected onto the box
  observer_.set_estimate(state.disturbance_estimate_deg_s2);
}

NominalJointModel MracDr::adapted_against() const noexcept { return params_.mrac.nominal; }

}  // namespace mrac::control
