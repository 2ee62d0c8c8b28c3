#pragma once
// mrac_dr's robust modifications (docs/experiment.md), switched on one at a time or together, and the
// measures the adaptation scenarios take of a run.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "mrac/control/adaptive_gains.hpp"
#include "mrac/experiment/run_loop.hpp"

namespace mrac::experiment {

enum class AdaptationVariant {
  kConfigured,   ///< the control YAML as it is
  kFrozen,       ///< γ = 0: the same law without adaptation
  kSigma,        ///< + σ-modification (σ = 30 on every joint)
  kEModification,
  kDeadZone,     ///< + a dead zone of 3σ of the noise-only s
  kNormalised,   ///< + normalised gradient, κ = 1e-3 deg⁻², with γ ×3 to keep its speed
  kRobust,       ///< + e-modification, dead zone and normalised gradient together
};

inline constexpr std::array<AdaptationVariant, 6> kModificationVariants{
    AdaptationVariant::kConfigured, AdaptationVariant::kSigma,
    AdaptationVariant::kEModification, AdaptationVariant::kDeadZone,
    AdaptationVariant::kNormalised, AdaptationVariant::kRobust};

/// "configured", "gamma0", "sigma", "e_mod", "dead_zone", "normalised", "robust".
const char* variant_name(AdaptationVariant variant) noexcept;

/// `laws` with every joint's mrac_dr changed as `variant` says. The e-modification's ν is
/// 30/p12 per joint: at a 1° position error it leaks like σ = 30.
JointLawParams with_variant(JointLawParams laws, AdaptationVariant variant);

/// The start of the adaptation: every gain × scale, or zero.
struct GainStart {
  const char* name;  // "nominal", "x0.3", "x3", "zero"
  double scale;
  bool zero;
};
inline constexpr std::array<GainStart, 4> kGainStarts{
    {{"nominal", 1.0, false}, {"x0.3", 0.3, false}, {"x3", 3.0, false}, {"zero", 0.0, true}}};

/// `laws` with mrac_dr started from `start`. The configured projection box is widened to hold
/// the start where it does not (a box must hold the initial gains); the widened box is the
/// union of the configured one and the start.
JointLawParams with_start(JointLawParams laws, const GainStart& start);

/// RMS of e over from_s < t <= to_s, per joint [deg].
JointValues window_rms_deg(const std::vector<CycleRecord>& cycles, double from_s, double to_s);
/// max |e| over the run, per joint [deg].
JointValues max_abs_error_deg(const std::vector<CycleRecord>& cycles);

/// Per joint: whether every k̂1, k̂2, φ̂ of the run stayed finite and within `bounds` (with a
/// relative tolerance of 1e-9), and the fraction of cycles with a gain on a bound.
struct GainBoundCheck {
  std::array<bool, kJointCount> inside{};
  JointValues time_on_bound{};
};
GainBoundCheck check_gain_bounds(const std::vector<CycleRecord>& cycles,
                                 const std::array<std::optional<control::GainBounds>,
                                                  kJointCount>& bounds);

/// mrac_dr's effective projection box per joint (nullopt = none).
std::array<std::optional<control::GainBounds>, kJointCount> mrac_dr_bounds(
    const JointLawParams& laws);

}  // namespace mrac::experiment
