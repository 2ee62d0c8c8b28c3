#pragma once
// The experiment's scenarios (docs/experiment.md) and the variants it also runs.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "mrac/experiment/run_loop.hpp"

namespace mrac::experiment {

struct Speed {
  const char* name;  // "slow" or "fast"
  double trajectory_period_s;
};
inline constexpr std::array<Speed, 2> kSpeeds{{{"slow", 20.0}, {"fast", 10.0}}};

/// A scenario fixes everything of a RunSpec but the law and the speed.
struct Scenario {
  std::string name;
  double control_period_s = 0.01;
  double duration_s = 40.0;
  double window_start_s = 2.0;
  std::optional<PayloadStep> payload;
};

/// "paper", "payload" or "rate1k"; nullopt for anything else.
std::optional<Scenario> find_scenario(const std::string& name);

RunSpec run_spec(const Scenario& scenario, control::LawId law, const Speed& speed);

/// mrac_dr with its nominal model (K0, a0) scaled: both the initial gains and the observer's
/// model change, as when the joint model is wrong.
struct NominalVariant {
  double gain_scale;
  double damping_scale;
};
/// K0 and a0 each off by ±30%: the four corners.
inline constexpr std::array<NominalVariant, 4> kNominalVariants{
    {{1.3, 1.3}, {1.3, 0.7}, {0.7, 1.3}, {0.7, 0.7}}};

/// "K0+30% a0-30%".
std::string variant_label(const NominalVariant& variant);
/// "K130_a070", for file names.
std::string variant_tag(const NominalVariant& variant);

/// `laws` with every joint's mrac_dr nominal model scaled by `variant`.
JointLawParams with_nominal_scaled(JointLawParams laws, const NominalVariant& variant);

/// The paper's RMS errors [deg] of `law` at `speed` (Tables 2 and 3); nullopt for mrac_dr.
std::optional<JointValues> paper_rms_deg(control::LawId law, const Speed& speed);

}  // namespace mrac::experiment
