#pragma once
/// Least-squares identification of one joint's model from a record of positions and commands
/// sampled every period T (docs/commissioning.md):
///   θ̈ = −a·θ̇ + g_s·(θ − θ_start) + K·(u(t − τ) + u_g − c·sign(θ̇))
/// K [deg/s²/V], damping a [1/s], gravity stiffness g_s [1/s²], gravity offset u_g [V] (the
/// voltage that holds the start pose), Coulomb friction c [V], dead time τ [s].
/// The model is fitted in its exact zero-order-hold discretisation (an ARX model on the second
/// difference of θ, well conditioned at T·a ≈ 1, with three input coefficients so that any τ
/// in [mT, (m+1)T) is exact), by two-stage least squares with θ two samples earlier as the
/// instruments (position noise would bias plain least squares), for each whole-period delay m;
/// the best m wins, the fraction of τ within the period follows from the three input
/// coefficients, and K, a and g_s from the discrete poles; then (prediction_horizon) the fit is
/// refined on its multi-step prediction error. Standard errors: the final criterion's
/// covariance propagated to the parameters (delta method); they assume white residuals and are
/// therefore optimistic. Set-up code (allocates); the record it reads is filled in the loop.
#include <cstddef>
#include <cstdint>
#include <span>

#include "mrac/common/error.hpp"

namespace mrac::ident {

struct EstimatorParams {
  double period_s = 0.01;
  double max_dead_time_s = 0.06;  ///< whole-period delays 0 .. max are tried
  /// |θ̇| below this counts as standing still for the Coulomb term.
  double sign_deadband_deg_s = 5.0;
  /// Two-stage least squares with delayed positions as instruments (against the noise bias);
  /// false: ordinary least squares.
  bool instrumental = true;
  /// > 1: the fit is refined on the error of predictions this many periods ahead (multi-step
  /// prediction error, Levenberg–Marquardt), which weights low frequencies more than the
  /// one-step equation; 0 or 1: off.
  std::ptrdiff_t prediction_horizon = 10;
  /// Each window's two initial positions fitted (multiple shooting: unbiased by position noise,
  /// within 13% on every joint of the rigid arm4_ideal.yaml) or taken as measured (biased by
  /// the noise, +20% on a noisy synthetic joint, but closer on the compliant joints of the
  /// calibrated arm4.yaml). docs/commissioning.md has the numbers.
  bool estimate_initial_positions = false;
  /// The record is also fitted in this many contiguous segments at the winning dead time; the
  /// standard errors of K and a are at least the spread of the segments' values over
  /// √segments (batch means: honest against coloured residuals and a structure the rigid
  /// model lacks, where the criterion's covariance is optimistic). 0 or 1: off.
  std::ptrdiff_t stderr_segments = 4;
  /// A fit whose K or a has a standard error above this fraction of its value is refused,
  /// with the values, as not reproducible; 0: off.
  double max_relative_stderr = 0.5;
  /// The drive's voltage (or current) loop time constant [s] as its datasheet states it: a
  /// first-order lag between the command and the motor, divided out of the fit (its pole and
  /// the mechanical one are interchangeable from u to θ, so no fit can tell them apart; with
  /// it known, K and a are the mechanics'). 0: no lag (the rigid model takes it as part of a).
  double drive_lag_s = 0.0;
};

Result<void> validate(const EstimatorParams& params);

/// A value and its standard error (1 σ), in the value's unit.
struct Estimate {
  double value = 0.0;
  double standard_error = 0.0;
};

struct JointModelEstimate {
  Estimate gain_deg_s2_per_v;
  Estimate damping_per_s;
  Estimate gravity_stiffness_per_s2;
  Estimate gravity_offset_v;
  Estimate coulomb_v;
  Estimate dead_time_s;
  double residual_rms_deg = 0.0;  ///< one-step prediction error of θ
  std::size_t samples = 0;
  /// Batch-means standard errors of K and a from `stderr_segments` segments (0: off, or
  /// fewer than two segments gave a physical fit, which counts as a 100% error).
  double gain_segment_stderr_deg_s2_per_v = 0.0;
  double damping_segment_stderr_per_s = 0.0;
};

/// The batch-means standard error of the mean of `values` (one per segment): their sample
/// standard deviation over √n; 0 for fewer than two values. Pure.
double batch_standard_error(std::span<const double> values) noexcept;

/// At most this many other joints' positions enter a joint's fit (the arm's other joints).
inline constexpr int kMaxCoupledJoints = 3;

/// Fits the model to positions θ[n] [deg] and the commands u[n] [V] applied over
/// [nT, (n+1)T); `coupled_deg` are the other joints' positions at the same samples (may be
/// empty), whose accelerations enter as inertial coupling (a held neighbour's reaction would
/// otherwise be taken for this joint's inertia). Errors: too few samples (< 50 after the delay), a
/// singular fit (no excitation), discrete poles that no second-order continuous model has, or
/// K or a not reproducible over the record's segments (max_relative_stderr).
Result<JointModelEstimate> estimate_joint_model(
    std::span<const double> position_deg, std::span<const double> voltage_v,
    std::span<const std::span<const double>> coupled_deg, const EstimatorParams& params);

}  // namespace mrac::ident
