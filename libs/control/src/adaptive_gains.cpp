#include "mrac/control/adaptive_gains.hpp"

#include <array>
#include <cmath>
#include <string>
#include <utility>

#include "check.hpp"

namespace mrac::control {
namespace {

Eigen::Vector3d as_vector(const AdaptiveGains& gains) {
  return {gains.k1_v_per_deg, gains.k2_v_s_per_deg, gains.phi_v_per_deg};
}

}  // namespace

AdaptiveGains ideal_gains(double gain_deg_s2_per_v, double damping_per_s,
                          double natural_frequency_rad_s, double damping_ratio) noexcept {
  const double wn = natural_frequency_rad_s;
  return {.k1_v_per_deg = -wn * wn / gain_deg_s2_per_v,
          .k2_v_s_per_deg = (damping_per_s - 2.0 * damping_ratio * wn) / gain_deg_s2_per_v,
          .phi_v_per_deg = wn * wn / gain_deg_s2_per_v};
}

AdaptiveGains ideal_gains(const NominalJointModel& nominal, double natural_frequency_rad_s,
                          double damping_ratio) noexcept {
  const double wn = natural_frequency_rad_s;
  const double k = nominal.gain_deg_s2_per_v;
  // g_s θ + K k1 θ = −ωn² θ: the feedback must also cancel the gravity stiffness.
  return {.k1_v_per_deg = -(wn * wn + nominal.gravity_stiffness_per_s2) / k,
          .k2_v_s_per_deg = (nominal.damping_per_s - 2.0 * damping_ratio * wn) / k,
          .phi_v_per_deg = wn * wn / k};
}

Result<void> validate(const AdaptationParams& params) {
  for (const auto& [name, value] : {std::pair{"gamma1", params.gamma1},
                                    {"gamma2", params.gamma2},
                                    {"p12", params.p12},
                                    {"p22", params.p22},
                                    {"sigma_leakage", params.sigma_leakage},
                                    {"e_modification", params.e_modification},
                                    {"gradient_normalisation", params.gradient_normalisation},
                                    {"initial_gain_scale", params.initial_gain_scale}}) {
    if (auto ok = detail::check_non_negative(name, value); !ok) {
      return ok;
    }
  }
  if (auto ok = detail::check(params.p12 + params.p22 > 0.0, "p12 + p22", params.p12 + params.p22,
                              "must be > 0");
      !ok) {
    return ok;
  }
  if (params.projection) {
    constexpr std::array<const char*, 3> kNames{"k1_v_per_deg", "k2_v_s_per_deg", "phi_v_per_deg"};
    const Eigen::Vector3d lower = as_vector(params.projection->min);
    const Eigen::Vector3d upper = as_vector(params.projection->max);
    for (int i = 0; i < 3; ++i) {
      if (!(std::isfinite(lower(i)) && std::isfinite(upper(i)) && lower(i) <= upper(i))) {
        return fail(std::string("projection.") + kNames[static_cast<std::size_t>(i)] + ": [" +
                    detail::number_text(lower(i)) + ", " + detail::number_text(upper(i)) +
                    "] must be finite with min <= max");
      }
    }
  }
  return {};
}

Result<GainAdaptation> GainAdaptation::create(const AdaptationParams& params,
                                              const AdaptiveGains& initial) {
  return create(params, initial, initial);
}

Result<GainAdaptation> GainAdaptation::create(const AdaptationParams& params,
                                              const AdaptiveGains& initial,
                                              const AdaptiveGains& prior) {
  if (auto ok = validate(params); !ok) {
    return std::unexpected(ok.error());
  }
  GainAdaptation adaptation;
  adaptation.params_ = params;
  adaptation.rates_ = {params.gamma1, params.gamma1, params.gamma2};
  adaptation.initial_ = as_vector(initial);
  adaptation.prior_ = as_vector(prior);
  if (!adaptation.initial_.allFinite() || !adaptation.prior_.allFinite()) {
    return fail("initial and prior gains must be finite");
  }
  if (params.projection) {
    adaptation.lower_ = as_vector(params.projection->min);
    adaptation.upper_ = as_vector(params.projection->max);
    const Eigen::Vector3d& g = adaptation.initial_;
    if ((g.array() < adaptation.lower_.array()).any() ||
        (g.array() > adaptation.upper_.array()).any()) {
      return fail("initial gains [" + detail::number_text(g(0)) + ", " + detail::number_text(g(1)) +
                  ", " + detail::number_text(g(2)) + "] lie outside the projection bounds");
    }
  }
  adaptation.gains_ = adaptation.initial_;
  return adaptation;
}

void GainAdaptation::adapt(double sliding_error, const Eigen::Vector3d& regressor, double dt_s,
                           bool saturated) noexcept {
  if (saturated && params_.freeze_on_saturation) {
    return;
  }
  // eq. (12), forward Euler, normalised, plus σ- and e-modification towards the prior.
  const double normaliser = 1.0 + params_.gradient_normalisation * regressor.squaredNorm();
  const double leakage =
      params_.sigma_leakage + params_.e_modification * std::abs(sliding_error);
  gains_ -= dt_s * rates_.cwiseProduct(sliding_error / normaliser * regressor +
                                       leakage * (gains_ - prior_));
  if (params_.projection) {
    gains_ = gains_.cwiseMax(lower_).cwiseMin(upper_);
  }
}

void GainAdaptation::set_gains(const AdaptiveGains& gains) noexcept {
  gains_ = as_vector(gains);
  if (params_.projection) {
    gains_ = gains_.cwiseMax(lower_).cwiseMin(upper_);
  }
}

}  // namespace mrac::control
