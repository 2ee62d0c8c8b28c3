#pragma once
/// mrac_dr's loop stiffness from a measurement of the arm (docs/mrac_dr.md, "The loop from the
/// measured ultimate gain"). The joint's ultimate gain Ku [V/deg] and period Tu [s]
/// (Ziegler-Nichols' closed-loop experiment, `mrac-zn-tune`) set the reference model:
///   ωn = min(√(ρ·Ku·K0), β·2π/Tu),  ξ = max(ξ configured (or the rule's own), a0/(2ωn)),
/// so k2 = (a0 − 2ξωn)/K0 ≤ 0 (no positive velocity feedback), the ideal position gain is |k1| = ωn²/K0 ≤ ρ·Ku and the loop's bandwidth stays below the
/// frequency where the arm's phase reaches −180° by the margin β. A K0 off by ±30% moves ωn by at
/// most ±14% and leaves |k1| ≤ ρ·Ku; the projection box (ultimate_gain_box()) bounds the adapted
/// gains by the measurement too.
#include <optional>

#include "mrac/common/error.hpp"
#include "mrac/control/adaptive_gains.hpp"
#include "mrac/control/reference_model.hpp"

namespace mrac::control {

/// What the ultimate-gain experiment measured on the joint (never a simulator's parameter).
struct UltimateGainMeasurement {
  double gain_v_per_deg = 0.0;  ///< Ku: the proportional gain at the stability limit
  double period_s = 0.0;        ///< Tu: the period of the sustained oscillation
};

struct UltimateGainLoopParams {
  /// ρ: the position gain |k1| as a fraction of Ku (pid_zn's Kp is 0.6); 0 = off (the
  /// configured reference model is used).
  double gain_fraction = 0.0;
  /// β: ωn at most β·2π/Tu, below the frequency where the arm's phase reaches −180°.
  double max_bandwidth_fraction = 0.5;
  /// ξ of the reference model, raised to a0/(2ωn) if below; 0 = the configured model's.
  double damping_ratio = 0.0;
  /// κ: the adapted |k1| at most κ·Ku (the projection box, ultimate_gain_box()).
  double max_gain_fraction = 0.5;
  /// κv: the adapted k2 within k2* ± κv·Ku·Tu/(2π), a velocity gain worth κv·Ku at 2π/Tu.
  double velocity_gain_fraction = 0.1;
  std::optional<UltimateGainMeasurement> measured;

  bool on() const noexcept { return gain_fraction > 0.0; }
};

/// Errors name the key: a fraction out of range, or the rule on without a measurement.
Result<void> validate(const UltimateGainLoopParams& params);

/// The reference model the rule gives on `nominal` (K0, a0; g_s is left to the observer), with
/// `configured`'s input hold; `configured` itself when the rule is off. Set-up code.
ReferenceModelParams reference_model_from_ultimate_gain(
    const UltimateGainLoopParams& params, const NominalJointModel& nominal,
    const ReferenceModelParams& configured) noexcept;

/// The projection box the rule gives, around the ideal gains g* on `nominal` of `reference` (the
/// rule's reference model): k1 in [max(4·k1*, −κ·Ku), k1*/4], k2 in k2* ± κv·Ku·Tu/(2π),
/// φ in [φ*/4, 4·φ*]. So the adapted gains, too, stay bounded by the measurement. Set-up code.
GainBounds ultimate_gain_box(const UltimateGainLoopParams& params, const NominalJointModel& nominal,
                             const ReferenceModelParams& reference) noexcept;

}  // namespace mrac::control
