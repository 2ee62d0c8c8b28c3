#pragma once
/// The paper's model reference adaptive controller, eqs. (9), (12) and (16).
#include "mrac/common/error.hpp"
#include "mrac/control/adapted_state.hpp"
#include "mrac/control/adaptive_gains.hpp"
#include "mrac/control/reference_model.hpp"
#include "mrac/control/types.hpp"

namespace mrac::control {

struct MracParams {
  ReferenceModelParams reference_model;
  NominalJointModel nominal;  ///< gives the initial gains when adaptation.initial_gains is kNominal
  AdaptationParams adaptation;
  double voltage_limit_v = kDefaultVoltageLimit_v;
};

Result<void> validate(const MracParams& params);

/// ideal_gains() of the nominal model × `initial_gain_scale`, or zero, as
/// `params.adaptation.initial_gains` says.
AdaptiveGains initial_gains(const MracParams& params) noexcept;

/// u = k̂·x + φ̂·r with x = [θ, θ̇] and r from the inverse reference model; the gains adapt with
/// e = x − xm. The reference model starts at the measured state on the first step after reset.
class Mrac {
 public:
  /// `period_s` is the control period at which the reference model is discretised.
  static Result<Mrac> create(const MracParams& params, double period_s);
  /// From parts already built: a law on top of this one (MracDr) builds its own adaptation
  /// (another projection box, start and prior). `params` gives the reference model's ωn and ζ,
  /// the voltage limit of step() and the nominal model of adapted_state().
  static Mrac from_parts(const MracParams& params, const ReferenceModel& reference,
                         const GainAdaptation& adaptation) noexcept {
    return {params, reference, adaptation};
  }

  /// One control cycle; `dt_s` (the period) scales the adaptation.
  /// Real-time: no allocation, locks or I/O.
  LawOutput step(const MeasurementDeg& measurement, const SetpointDeg& setpoint,
                 double dt_s) noexcept;
  /// Back to the initial gains; the reference model restarts on the next step.
  void reset() noexcept;
  LawDiagnostics diagnostics() const noexcept { return diagnostics_; }
  AdaptiveGains gains() const noexcept { return adaptation_.gains(); }

  /// One cycle's tracking part (the first part of step()).
  struct Tracking {
    Eigen::Vector2d x;          ///< [θ, θ̇] measured [deg, deg/s]
    double r;                   ///< reference input, eq. (16) [deg]
    Eigen::Vector2d error;      ///< e = x − xm, eq. (10)
    Eigen::Vector3d regressor;  ///< w = [θ, θ̇, r]
    bool restarted;             ///< the reference model (re)started at x this cycle
  };
  /// step() in parts, for a law built on this one (MracDr): track(), the command from
  /// command_v(), adapt() with sliding_error(), then record(). step() is exactly these.
  /// Real-time (each): no allocation, locks or I/O.
  Tracking track(const MeasurementDeg& measurement, const SetpointDeg& setpoint) noexcept;
  /// k̂·w, eq. (9) before the clamp [V].
  double command_v(const Tracking& tracking) const noexcept {
    return adaptation_.command_v(tracking.regressor);
  }
  /// s of eq. (12) for the error e.
  double sliding_error(const Eigen::Vector2d& error) const noexcept {
    return adaptation_.sliding_error(error);
  }
  /// One step of eq. (12) with the sliding error s and the regressor w.
  void adapt(double sliding_error, const Eigen::Vector3d& regressor, double dt_s,
             bool saturated) noexcept {
    adaptation_.adapt(sliding_error, regressor, dt_s, saturated);
  }
  /// Sets diagnostics() for this cycle; `disturbance_estimate_v` as in LawDiagnostics.
  void record(const MeasurementDeg& measurement, const SetpointDeg& setpoint,
              double disturbance_estimate_v) noexcept;

  /// The learned state (adapted_state.hpp). Real-time: no allocation, locks or I/O.
  AdaptedState adapted_state() const noexcept;
  /// reset(), then continues from `state`'s gains (and d̂ for mrac_dr), projected onto the
  /// box: the fast state restarts from the next measurement. Real-time: no allocation, locks or
  /// I/O.
  void restore(const AdaptedState& state) noexcept;
  /// The nominal model the gains adapt against (adapted_model() for mrac_dr).
  NominalJointModel adapted_against() const noexcept;
  /// The projection box in use; nullopt = none.
  const std::optional<GainBounds>& projection() const noexcept {
    return adaptation_.params().projection;
  }
  const MracParams& params() const noexcept { return params_; }

 private:
  Mrac(const MracParams& params, const ReferenceModel& reference, const GainAdaptation& adaptation)
      : params_(params), reference_(reference), adaptation_(adaptation) {}

  MracParams params_;
  ReferenceModel reference_;
  GainAdaptation adaptation_;
  bool started_ = false;
  LawDiagnostics diagnostics_{};
};

}  // namespace mrac::control
