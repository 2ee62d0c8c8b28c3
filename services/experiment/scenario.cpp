#include "scenario.hpp"

#include <cmath>
#include <cstdio>
#include <string_view>

namespace mrac::experiment {

std::optional<Scenario> find_scenario(const std::string& name) {
  if (name == "paper") {
    return Scenario{.name = name, .payload = std::nullopt};
  }
  if (name == "payload") {  // +0.5 kg at the tool point at t = 20 s; RMS over 20-40 s
    return Scenario{.name = name, .window_start_s = 20.0, .payload = PayloadStep{20.0, 0.5}};
  }
  if (name == "rate1k") {
    return Scenario{.name = name, .control_period_s = 0.001, .payload = std::nullopt};
  }
  return std::nullopt;
}

RunSpec run_spec(const Scenario& scenario, control::LawId law, const Speed& speed) {
  return {.law = law,
          .trajectory = {.amplitude_deg = 30.0, .period_s = speed.trajectory_period_s},
          .control_period_s = scenario.control_period_s,
          .duration_s = scenario.duration_s,
          .window_start_s = scenario.window_start_s,
          .payload = scenario.payload};
}

namespace {

// "+30%" for 1.3.
std::string percent(double scale) {
  std::array<char, 16> text{};
  std::snprintf(text.data(), text.size(), "%+ld%%", std::lround((scale - 1.0) * 100.0));
  return text.data();
}

// "130" for 1.3, "070" for 0.7.
std::string three_digits(double scale) {
  std::array<char, 16> text{};
  std::snprintf(text.data(), text.size(), "%03ld", std::lround(scale * 100.0));
  return text.data();
}

}  // namespace

std::string variant_label(const NominalVariant& variant) {
  std::string label = "K0";
  label += percent(variant.gain_scale);
  label += " a0";
  label += percent(variant.damping_scale);
  return label;
}

std::string variant_tag(const NominalVariant& variant) {
  std::string tag = "K";
  tag += three_digits(variant.gain_scale);
  tag += "_a";
  tag += three_digits(variant.damping_scale);
  return tag;
}

JointLawParams with_nominal_scaled(JointLawParams laws, const NominalVariant& variant) {
  for (control::LawParams& joint : laws) {
    control::NominalJointModel& nominal = joint.mrac_dr.mrac.nominal;
    nominal.gain_deg_s2_per_v *= variant.gain_scale;
    nominal.damping_per_s *= variant.damping_scale;
  }
  return laws;
}

std::optional<JointValues> paper_rms_deg(control::LawId law, const Speed& speed) {
  const bool slow = std::string_view(speed.name) == "slow";
  switch (law) {
    case control::LawId::kPid:  // Tables 2 and 3
      return slow ? JointValues{0.6125, 0.4219, 0.5584, 0.5470}
                  : JointValues{1.2380, 0.8374, 1.1138, 0.9630};
    case control::LawId::kTdeNtsm:
      return slow ? JointValues{0.3408, 0.1695, 0.2592, 0.5023}
                  : JointValues{0.9515, 0.4391, 0.5598, 0.9557};
    case control::LawId::kMrac:
      return slow ? JointValues{0.1960, 0.1458, 0.1701, 0.1687}
                  : JointValues{0.3156, 0.1448, 0.2724, 0.2321};
    case control::LawId::kMracDr:
      return std::nullopt;
  }
  return std::nullopt;
}

}  // namespace mrac::experiment
