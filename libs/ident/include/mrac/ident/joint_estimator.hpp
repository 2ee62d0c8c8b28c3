#pragma once
/// Least-squares identification of one joint's model from a record of positions and commands
/// sampled every period T (docs/commissioning.md):
///   θ̈ = −a·θ̇ + g_s·(θ − θ_start) + K·(u(t − τ) + u_g − c·sign(θ̇))
/// K [deg/s²/V], damping a [1/s], gravity stiffness g_s [1/s²], gravity offset u_g [V] (the
/// voltage that holds the start pose), Coulomb friction c [V], dead time τ [s].
/// The model is fitted in its exact zero-order-hold discretisation (an ARX model on the second
/// difference of θ, well conditioned at T·a ≈ 1), for each τ on a grid; the best τ wins, and
/// the continuous parameters follow from the discrete poles. Standard errors: the least-squares
/// covariance propagated to the parameters (delta method); τ's from the curvature of the
/// residual over the grid. Set-up code (allocates); the record it reads is filled in the loop.
#include <cstddef>
#include <span>

#include "mrac/common/error.hpp"

namespace mrac::ident {

struct EstimatorParams {
  double period_s = 0.01;
  double max_dead_time_s = 0.06;   ///< the grid of τ: 0 .. max in steps of dead_time_step_s
  double dead_time_step_s = 0.001;
  /// |θ̇| below this counts as standing still for the Coulomb term.
  double sign_deadband_deg_s = 5.0;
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
};

/// Fits the model to positions θ[n] [deg] and the commands u[n] [V] applied over
/// [nT, (n+1)T). Errors: too few samples (< 50 after the delay), a singular fit (no
/// excitation), or discrete poles that no second-order continuous model has.
Result<JointModelEstimate> estimate_joint_model(std::span<const double> position_deg,
                                                std::span<const double> voltage_v,
                                                const EstimatorParams& params);

}  // namespace mrac::ident
