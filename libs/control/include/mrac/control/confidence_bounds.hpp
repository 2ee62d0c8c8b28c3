#pragma once
/// Projection bounds from the nominal model's confidence (docs/mrac_dr.md): the box of the ideal gains
/// of every plant that commissioning's standard errors leave plausible, instead of a hand-set box.
#include "mrac/control/adaptive_gains.hpp"
#include "mrac/control/reference_model.hpp"

namespace mrac::control {

struct ConfidenceBoxParams {
  double sigmas = 4.0;  ///< half-width of K and a in standard errors
  /// Smallest half-width of K and a relative to K0 and a0: a floor for an optimistic standard
  /// error, and room for a payload the model has not seen.
  double min_relative_width = 0.25;
};

/// The bounds of ideal_gains() over K ∈ K0 ± wK (at least 0.1·K0), a ∈ a0 ± wa and
/// g_s between 0 and 2·g_s0 (the gravity stiffness changes with the pose), where
/// w = max(sigmas·stderr, min_relative_width·|value|). Set-up code.
GainBounds confidence_bounds(const NominalJointModel& nominal, double gain_stderr_deg_s2_per_v,
                             double damping_stderr_per_s, const ReferenceModelParams& reference,
                             const ConfidenceBoxParams& box) noexcept;

}  // namespace mrac::control
