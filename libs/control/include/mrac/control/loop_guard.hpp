#pragma once
/// A supervisor for an adaptive joint loop (MracDr): when the law's own tracking error, against
/// its reference model, leaves the band the healthy loop keeps, the joint is handed to a
/// conservative fixed-gain loop, the joint's own Table 1 PID, over a short ramp, and stays there
/// until reset(). On random arms a payload can leave the adaptive loop too soft against gravity
/// (its gains are set for the nominal K0, and the observer's boost K0/K fades below its bandwidth)
/// or ringing at the joint's compliance; there a low-gain PID holds the joint (docs/experiment.md,
/// "The Monte-Carlo"). The weight on the fallback is
///   S ← max(0, S + (|θm − θ| − trip_error_deg)·T)   (a CUSUM of the excess error, θm the
///                                                    reference model; S = 0 at start),
///   tripped once S > trip_budget_deg_s (with a budget of 0: once |θm − θ| > trip_error_deg),
///   w ← min(1, w + T/blend_s) once tripped, else 0,
///   u = (1 − w)·u_adaptive + w·u_fallback.
/// The fallback is stepped every cycle, so its derivative filter is warm at the hand-over.
#include "mrac/common/error.hpp"
#include "mrac/control/pid.hpp"
#include "mrac/control/types.hpp"

namespace mrac::control {

struct LoopGuardParams {
  /// |θm − θ| above which the excess accumulates [deg]; 0 = off.
  double trip_error_deg = 0.0;
  /// The accumulated excess at which the fallback takes over [deg·s]: a short transient, such
  /// as the planner's start, stays under it, a joint that falls does not; 0 = at the first
  /// excess.
  double trip_budget_deg_s = 0.0;
  /// The hand-over ramp from the adaptive law to the fallback [s].
  double blend_s = 0.05;
  /// The conservative loop (the joint's `pid:` section in the control YAML).
  PidParams fallback;
};

/// Checks the parameters of a guard that is on (trip_error_deg > 0).
Result<void> validate(const LoopGuardParams& params);

class LoopGuard {
 public:
  /// A guard that is off (trip_error_deg = 0) passes every command through and needs no
  /// valid fallback.
  static Result<LoopGuard> create(const LoopGuardParams& params, double period_s);

  /// This cycle's command before the clamp, from the adaptive law's `adaptive_v` and its
  /// tracking error θ − θm [deg]; the fallback tracks `setpoint`.
  /// Real-time: no allocation, locks or I/O.
  double step(const MeasurementDeg& measurement, const SetpointDeg& setpoint,
              double model_error_deg, double adaptive_v, double dt_s) noexcept;
  /// Back to the adaptive law. Real-time: no allocation, locks or I/O.
  void reset() noexcept;

  bool on() const noexcept { return params_.trip_error_deg > 0.0; }
  /// w: 0 = the adaptive law alone, 1 = the fallback alone.
  double fallback_weight() const noexcept { return weight_; }
  /// Whether the error has crossed the trip level since the last reset().
  bool tripped() const noexcept { return tripped_; }
  /// S, the accumulated excess error [deg·s].
  double excess_deg_s() const noexcept { return excess_deg_s_; }

 private:
  LoopGuard(const LoopGuardParams& params, const Pid& fallback)
      : params_(params), fallback_(fallback) {}

  LoopGuardParams params_;
  Pid fallback_;
  double weight_ = 0.0;
  double excess_deg_s_ = 0.0;
  bool tripped_ = false;
};

}  // namespace mrac::control
