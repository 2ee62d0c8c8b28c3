#pragma once
/// MRAC with disturbance rejection (law `mrac_dr`), the paper's "future work": the MRAC of
/// eqs. (9) and (12) on a joint that a disturbance observer makes look like its nominal model.
/// The design and its measurements are in docs/mrac_dr.md.
#include <optional>

#include "mrac/common/error.hpp"
#include "mrac/control/adapted_state.hpp"
#include "mrac/control/confidence_bounds.hpp"
#include "mrac/control/disturbance_observer.hpp"
#include "mrac/control/loop_guard.hpp"
#include "mrac/control/mrac.hpp"
#include "mrac/control/noise_dead_zone.hpp"
#include "mrac/control/observer_backoff.hpp"
#include "mrac/control/types.hpp"
#include "mrac/control/ultimate_gain_loop.hpp"

namespace mrac::control {

/// The standard errors of the nominal model's K and a, as commissioning reports them;
/// nullopt = unknown (the configured projection box is used).
struct NominalModelConfidence {
  std::optional<double> gain_stderr_deg_s2_per_v;
  std::optional<double> damping_stderr_per_s;
};

struct MracDrParams {
  /// The MRAC part; `mrac.nominal` is also the disturbance observer's model.
  MracParams mrac;
  NominalModelConfidence confidence;
  double disturbance_bandwidth_rad_s = 0.0;  ///< ωf of the observer's low-pass filter
  double disturbance_limit_v = 0.0;          ///< clamp on the compensation [V]; 0 = observer off
  /// Time constant of the low-pass on the velocity signals that drive the adaptation.
  double adaptation_filter_time_constant_s = 0.0;
  /// Dead zone on s of this many standard deviations of the s that the measured position
  /// noise alone gives (NoiseDeadZone); 0 = off.
  double dead_zone_sigmas = 0.0;
  /// Projection onto the box of ideal gains that `confidence` leaves plausible
  /// (confidence_bounds()), in place of `mrac.adaptation.projection`, when both standard errors
  /// are known; `confidence_box.sigmas` = 0 = off.
  ConfidenceBoxParams confidence_box{.sigmas = 0.0, .min_relative_width = 0.25};
  /// Observer bandwidth back-off (ObserverBackoff): the RMS of the compensation's
  /// oscillation [V] at which ωf is lowered half-way to `observer_min_bandwidth_rad_s`;
  /// 0 = off (ωf fixed).
  double observer_backoff_limit_v = 0.0;
  double observer_min_bandwidth_rad_s = 10.0;  ///< the floor of the back-off [rad/s]
  /// The observer's command dead time [s] (DisturbanceObserverParams::command_delay_s), e.g.
  /// commissioning's dead time; 0 = a command acts from its own period on.
  double observer_command_delay_s = 0.0;
  /// The reference model from the joint's measured ultimate gain (ultimate_gain_loop.hpp) in
  /// place of `mrac.reference_model`; off by default.
  UltimateGainLoopParams loop_from_ultimate_gain;
  /// The supervisor that hands the joint to its fallback PID when |θm − θ| leaves the band
  /// (LoopGuard); `loop_guard.trip_error_deg` = 0 = off. The adaptation freezes while the
  /// fallback has any weight.
  LoopGuardParams loop_guard;
};

/// `params` with the loop from the ultimate gain applied when it is on: the reference model from
/// the measurement and the nominal K0, a0, and the rule's projection box (ultimate_gain_box()) in
/// place of the configured and the confidence box. Unchanged when off; applying it twice changes
/// nothing. The other functions here and MracDr apply it themselves. Set-up code.
MracDrParams resolved(const MracDrParams& params) noexcept;

/// The model whose ideal gains mrac_dr starts from (×initial_gain_scale) and leaks towards:
/// `mrac` itself, but without the gravity stiffness g_s while the observer is on, because the
/// observer's d̂ already holds gravity (d = θ̈ + a0·θ̇ − K0·u), so within its bandwidth the
/// joint looks like θ̈ = −a0·θ̇ + K0·u. Counting g_s twice left a steady amplitude error of
/// g_s/(ωn² + g_s) (9% on joint 2) that the slow adaptation had to remove.
MracParams adapted_model(const MracDrParams& params) noexcept;

/// The projection box mrac_dr uses: from the confidence when it is on and known, else the
/// configured one (nullopt = no projection).
std::optional<GainBounds> effective_projection(const MracDrParams& params) noexcept;

Result<void> validate(const MracDrParams& params);

/// u = k̂·x + φ̂·r − d̂/K0, with d̂ from DisturbanceObserver. The gains adapt by eq. (12), but
/// the velocity error e2 and the velocity in the regressor are low-pass filtered first: the
/// Δcounts/period velocity's quantisation noise, present in both s and w, would otherwise bias
/// k̂2 (E[s·θ̇] contains p22·σv²). Optional robust modifications (docs/mrac_dr.md): σ- and
/// e-modification towards the nominal model's gains, a normalised gradient, a dead zone from
/// the measured noise, projection from the model's confidence. Initial gains outside a
/// confidence box start on its boundary.
class MracDr {
 public:
  static Result<MracDr> create(const MracDrParams& params, double period_s);

  /// Real-time: no allocation, locks or I/O.
  LawOutput step(const MeasurementDeg& measurement, const SetpointDeg& setpoint,
                 double dt_s) noexcept;
  /// While this law's output is not the one applied (a silent controller): the voltage the
  /// drive applied over the last period, which the observer then uses in place of this law's
  /// last command. Call before step(). Real-time: no allocation, locks or I/O.
  void use_applied_voltage(double applied_voltage_v) noexcept {
    observer_.correct_last_command(applied_voltage_v);
  }
  /// Back to the initial gains with an empty observer.
  void reset() noexcept;
  /// disturbance_estimate is the observer's compensation −d̂/K0 [V].
  LawDiagnostics diagnostics() const noexcept { return mrac_.diagnostics(); }
  AdaptiveGains gains() const noexcept { return mrac_.gains(); }
  /// The learned state (adapted_state.hpp). Real-time: no allocation, locks or I/O.
  AdaptedState adapted_state() const noexcept;
  /// reset(), then continues from `state`'s gains (and d̂ for mrac_dr), projected onto the
  /// box: the fast state restarts from the next measurement. Real-time: no allocation, locks or
  /// I/O.
  void restore(const AdaptedState& state) noexcept;
  /// The nominal model the gains adapt against (adapted_model() for mrac_dr).
  NominalJointModel adapted_against() const noexcept;
  /// The projection box in use; nullopt = none.
  const std::optional<GainBounds>& projection() const noexcept { return mrac_.projection(); }
  /// The observer's bandwidth now (ωf unless the back-off lowered it) [rad/s].
  double observer_bandwidth_rad_s() const noexcept { return backoff_.bandwidth_rad_s(); }
  /// The loop guard's state: its fallback's weight in the command (0: the adaptive law) and
  /// whether it has tripped since the last reset().
  const LoopGuard& loop_guard() const noexcept { return guard_; }
  const MracDrParams& params() const noexcept { return params_; }

 private:
  MracDr(const MracDrParams& params, const Mrac& mrac, const DisturbanceObserver& observer,
         const NoiseDeadZone& dead_zone, const ObserverBackoff& backoff, const LoopGuard& guard,
         double filter_smoothing)
      : params_(params),
        mrac_(mrac),
        observer_(observer),
        dead_zone_(dead_zone),
        backoff_(backoff),
        guard_(guard),
        filter_smoothing_(filter_smoothing) {}

  MracDrParams params_;
  Mrac mrac_;  // the reference model, the gains and their eq. (12) step
  DisturbanceObserver observer_;
  NoiseDeadZone dead_zone_;
  ObserverBackoff backoff_;
  LoopGuard guard_;
  double filter_smoothing_;  // 1 − exp(−T/τ), 1 when unfiltered
  double filtered_velocity_deg_s_ = 0.0;
  double filtered_velocity_error_deg_s_ = 0.0;
};

}  // namespace mrac::control
