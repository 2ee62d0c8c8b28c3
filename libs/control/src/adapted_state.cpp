// JointLaw's warm-start side: the adapted state out, checked, and back in.
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <type_traits>

#include "check.hpp"
#include "mrac/control/joint_law.hpp"

namespace mrac::control {
namespace {

template <class Law>
constexpr bool kAdaptive = std::is_same_v<Law, Mrac> || std::is_same_v<Law, MracDr>;

bool finite(const AdaptedState& s) noexcept {
  return std::isfinite(s.gains.k1_v_per_deg) && std::isfinite(s.gains.k2_v_s_per_deg) &&
         std::isfinite(s.gains.phi_v_per_deg) && std::isfinite(s.disturbance_estimate_deg_s2) &&
         std::isfinite(s.model.gain_deg_s2_per_v) && std::isfinite(s.model.damping_per_s) &&
         std::isfinite(s.model.gravity_stiffness_per_s2);
}

// Equal up to the rounding of a decimal round trip (the file keeps 17 digits).
bool same(double a, double b) { return std::abs(a - b) <= 1e-12 * std::max(1.0, std::abs(b)); }

Result<void> check_model(const NominalJointModel& file, const NominalJointModel& configured) {
  const std::array<const char*, 3> names{"model.gain_deg_s2_per_v", "model.damping_per_s",
                                         "model.gravity_stiffness_per_s2"};
  const std::array<double, 3> a{file.gain_deg_s2_per_v, file.damping_per_s,
                                file.gravity_stiffness_per_s2};
  const std::array<double, 3> b{configured.gain_deg_s2_per_v, configured.damping_per_s,
                                configured.gravity_stiffness_per_s2};
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!same(a[i], b[i])) {
      return fail(std::string(names[i]) + ": " + detail::number_text(a[i]) +
                  " is not the configured nominal model's " + detail::number_text(b[i]) +
                  " (the gains were adapted against another model)");
    }
  }
  return {};
}

Result<void> check_gains(const AdaptiveGains& g, const std::optional<GainBounds>& box,
                         const AdaptiveGains& ideal) {
  const std::array<const char*, 3> names{"k1_v_per_deg", "k2_v_s_per_deg", "phi_v_per_deg"};
  const std::array<double, 3> value{g.k1_v_per_deg, g.k2_v_s_per_deg, g.phi_v_per_deg};
  std::array<double, 3> low{};
  std::array<double, 3> high{};
  std::string where;
  if (box) {
    low = {box->min.k1_v_per_deg, box->min.k2_v_s_per_deg, box->min.phi_v_per_deg};
    high = {box->max.k1_v_per_deg, box->max.k2_v_s_per_deg, box->max.phi_v_per_deg};
    where = "the projection box";
  } else {
    const double largest = std::max({std::abs(ideal.k1_v_per_deg), std::abs(ideal.k2_v_s_per_deg),
                                     std::abs(ideal.phi_v_per_deg)});
    const double limit = kWarmStartGainFactor * largest;
    low = {-limit, -limit, -limit};
    high = {limit, limit, limit};
    where = detail::number_text(kWarmStartGainFactor) + "x the largest ideal gain";
  }
  for (std::size_t i = 0; i < value.size(); ++i) {
    if (value[i] < low[i] || value[i] > high[i]) {
      return fail(std::string(names[i]) + ": " + detail::number_text(value[i]) + " lies outside [" +
                  detail::number_text(low[i]) + ", " + detail::number_text(high[i]) + "] (" +
                  where + ")");
    }
  }
  return {};
}

}  // namespace

std::optional<AdaptedState> JointLaw::adapted_state() const noexcept {
  return std::visit(
      [](const auto& law) -> std::optional<AdaptedState> {
        if constexpr (kAdaptive<std::decay_t<decltype(law)>>) {
          return law.adapted_state();
        } else {
          return std::nullopt;
        }
      },
      law_);
}

bool JointLaw::restore(const AdaptedState& state) noexcept {
  if (!finite(state)) {
    return false;
  }
  return std::visit(
      [&](auto& law) {
        if constexpr (kAdaptive<std::decay_t<decltype(law)>>) {
          law.restore(state);
          return true;
        } else {
          return false;
        }
      },
      law_);
}

Result<void> JointLaw::check_adapted_state(const AdaptedState& state) const {
  return std::visit(
      [&](const auto& law) -> Result<void> {
        using Concrete = std::decay_t<decltype(law)>;
        if constexpr (kAdaptive<Concrete>) {
          const std::array<std::pair<const char*, double>, 7> fields{
              {{"k1_v_per_deg", state.gains.k1_v_per_deg},
               {"k2_v_s_per_deg", state.gains.k2_v_s_per_deg},
               {"phi_v_per_deg", state.gains.phi_v_per_deg},
               {"disturbance_estimate_deg_s2", state.disturbance_estimate_deg_s2},
               {"model.gain_deg_s2_per_v", state.model.gain_deg_s2_per_v},
               {"model.damping_per_s", state.model.damping_per_s},
               {"model.gravity_stiffness_per_s2", state.model.gravity_stiffness_per_s2}}};
          for (const auto& [name, value] : fields) {
            if (auto ok = detail::check_finite(name, value); !ok) {
              return ok;
            }
          }
          if (auto ok = check_model(state.model, law.adapted_against()); !ok) {
            return ok;
          }
          const NominalJointModel model = law.adapted_against();
          const ReferenceModelParams* reference = nullptr;
          if constexpr (std::is_same_v<Concrete, Mrac>) {
            reference = &law.params().reference_model;
          } else {
            reference = &law.params().mrac.reference_model;
          }
          return check_gains(
              state.gains, law.projection(),
              ideal_gains(model, reference->natural_frequency_rad_s, reference->damping_ratio));
        } else {
          return fail(std::string(law_name(id())) + " has no adapted state to start from");
        }
      },
      law_);
}

}  // namespace mrac::control
