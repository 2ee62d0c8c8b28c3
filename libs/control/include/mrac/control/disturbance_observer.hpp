#pragma once
/// A disturbance observer for one joint: the time-delay estimate of the lumped disturbance
/// relative to a nominal model, low-pass filtered. Used by MracDr.
#include <array>

#include "mrac/common/error.hpp"
#include "mrac/control/adaptive_gains.hpp"

namespace mrac::control {

struct DisturbanceObserverParams {
  NominalJointModel nominal;
  double bandwidth_rad_s = 0.0;  ///< ωf of the first-order low-pass (Q) filter
  /// The command's dead time [s] before it moves the joint (the drive's input path), at most
  /// kMaxCommandDelayPeriods periods: the acceleration is paired with the commands that long
  /// before the two periods it averages. 0 = a command acts from its own period on.
  double command_delay_s = 0.0;
};

/// The largest command_delay_s, in control periods.
inline constexpr int kMaxCommandDelayPeriods = 60;

Result<void> validate(const DisturbanceObserverParams& params);

/// Estimates d in θ̈ = −a0·θ̇ + K0·u(t − τ) + d from the measured velocity and the applied
/// commands, with D = τ/T (command_delay_s in periods, linearly interpolated between commands):
///   d_raw(k) = (v(k) − v(k−1))/T + a0·(v(k) + v(k−1))/2 − K0·(u(k−1−D) + u(k−2−D))/2,
///   d̂(k) = d̂(k−1) + (1 − exp(−ωf·T))·(d_raw(k) − d̂(k−1)).
/// With v = Δposition/T (the drive's velocity), (v(k) − v(k−1))/T is the second difference of
/// position, which weighs the accelerations of the last two periods equally; hence the two
/// commands. d collects gravity, friction, coupling and the nominal model's error. Pairing the
/// acceleration with commands that have not acted yet (τ too short) puts the command's own
/// change into d̂, and the compensation then feeds it back: an inner loop that rings at about
/// π/τ when ωf is high (docs/mrac_dr.md).
class DisturbanceObserver {
 public:
  static Result<DisturbanceObserver> create(const DisturbanceObserverParams& params,
                                            double period_s);

  /// Takes the new velocity sample; returns d̂ [deg/s²]. Real-time: no allocation, locks or I/O.
  double update(double velocity_deg_s, double dt_s) noexcept;
  /// The command actually applied from this sample on (after the clamp).
  /// Real-time: no allocation, locks or I/O.
  void record_command(double voltage_v) noexcept;
  /// The command the drive really applied over the last period, in place of the one recorded
  /// last (which was not applied: a silent controller); recorded if none was.
  /// Real-time: no allocation, locks or I/O.
  void correct_last_command(double applied_voltage_v) noexcept;
  /// A new ωf from now on (ObserverBackoff). Real-time: no allocation, locks or I/O.
  void set_bandwidth(double bandwidth_rad_s, double dt_s) noexcept;
  /// Back to empty, at the configured ωf. Real-time: no allocation, locks or I/O.
  void reset() noexcept;
  /// Starts the filter at d̂ = `estimate_deg_s2` (a warm start; call after reset()).
  /// Real-time: no allocation, locks or I/O.
  void set_estimate(double estimate_deg_s2) noexcept { estimate_deg_s2_ = estimate_deg_s2; }

  double estimate_deg_s2() const noexcept { return estimate_deg_s2_; }
  const DisturbanceObserverParams& params() const noexcept { return params_; }

 private:
  DisturbanceObserver() = default;

  DisturbanceObserverParams params_{};
  double smoothing_ = 0.0;  // 1 − exp(−ωf·T)
  double configured_smoothing_ = 0.0;  // the same at the configured ωf, restored by reset()
  double estimate_deg_s2_ = 0.0;
  double previous_velocity_deg_s_ = 0.0;
  /// The command `lag` periods back, lag ≥ 1 (u(k−1) is the one recorded last), linearly
  /// interpolated; 0 before the first command.
  double command_at(double lag) const noexcept;

  static constexpr int kHistory = kMaxCommandDelayPeriods + 4;
  std::array<double, kHistory> command_v_{};  // a ring: command_v_[newest_] = u(k−1)
  int newest_ = 0;
  double delay_periods_ = 0.0;  // command_delay_s / T
  int samples_ = 0;             // velocity samples seen, saturating at 2
  int commands_ = 0;            // commands recorded, saturating at kHistory
};

}  // namespace mrac::control
