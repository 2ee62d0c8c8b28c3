#include "adaptation_variants.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "mrac/control/mrac_dr.hpp"

namespace mrac::experiment {

const char* variant_name(AdaptationVariant variant) noexcept {
  switch (variant) {
    case AdaptationVariant::kConfigured:
      return "configured";
    case AdaptationVariant::kFrozen:
      return "gamma0";
    case AdaptationVariant::kSigma:
      return "sigma";
    case AdaptationVariant::kEModification:
      return "e_mod";
    case AdaptationVariant::kDeadZone:
      return "dead_zone";
    case AdaptationVariant::kNormalised:
      return "normalised";
    case AdaptationVariant::kRobust:
      return "robust";
  }
  return "?";
}

JointLawParams with_variant(JointLawParams laws, AdaptationVariant variant) {
  for (control::LawParams& joint : laws) {
    control::MracDrParams& p = joint.mrac_dr;
    control::AdaptationParams& a = p.mrac.adaptation;
    const bool robust = variant == AdaptationVariant::kRobust;
    if (variant == AdaptationVariant::kFrozen) {
      a.gamma1 = 0.0;
      a.gamma2 = 0.0;
    }
    if (variant == AdaptationVariant::kSigma) {
      a.sigma_leakage = 30.0;
    }
    if (variant == AdaptationVariant::kEModification || robust) {
      a.e_modification = 100.0 / a.p12;
    }
    if (variant == AdaptationVariant::kDeadZone) {
      p.dead_zone_sigmas = 3.0;
    }
    if (variant == AdaptationVariant::kNormalised || robust) {
      a.gradient_normalisation = 1e-3;
      a.gamma1 *= 3.0;
      a.gamma2 *= 3.0;
    }
  }
  return laws;
}

JointLawParams with_start(JointLawParams laws, const GainStart& start) {
  for (control::LawParams& joint : laws) {
    control::MracDrParams& p = joint.mrac_dr;
    control::AdaptationParams& a = p.mrac.adaptation;
    a.initial_gains = start.zero ? control::InitialGains::kZero : control::InitialGains::kNominal;
    a.initial_gain_scale = start.zero ? 1.0 : start.scale;
    if (a.projection) {
      const control::AdaptiveGains g = control::initial_gains(control::adapted_model(p));
      control::GainBounds& box = *a.projection;
      box.min = {std::min(box.min.k1_v_per_deg, g.k1_v_per_deg),
                 std::min(box.min.k2_v_s_per_deg, g.k2_v_s_per_deg),
                 std::min(box.min.phi_v_per_deg, g.phi_v_per_deg)};
      box.max = {std::max(box.max.k1_v_per_deg, g.k1_v_per_deg),
                 std::max(box.max.k2_v_s_per_deg, g.k2_v_s_per_deg),
                 std::max(box.max.phi_v_per_deg, g.phi_v_per_deg)};
    }
  }
  return laws;
}

JointValues window_rms_deg(const std::vector<CycleRecord>& cycles, double from_s, double to_s) {
  JointValues sum{};
  std::size_t count = 0;
  for (const CycleRecord& record : cycles) {
    if (record.t_s <= from_s || record.t_s > to_s) {
      continue;
    }
    ++count;
    for (std::size_t j = 0; j < kJointCount; ++j) {
      sum[j] += record.e_deg[j] * record.e_deg[j];
    }
  }
  JointValues rms{};
  for (std::size_t j = 0; j < kJointCount; ++j) {
    rms[j] = count > 0 ? std::sqrt(sum[j] / static_cast<double>(count)) : std::nan("");
  }
  return rms;
}

JointValues max_abs_error_deg(const std::vector<CycleRecord>& cycles) {
  JointValues worst{};
  for (const CycleRecord& record : cycles) {
    for (std::size_t j = 0; j < kJointCount; ++j) {
      const double e = std::abs(record.e_deg[j]);
      worst[j] = std::isfinite(e) ? std::max(worst[j], e) : INFINITY;
    }
  }
  return worst;
}

GainBoundCheck check_gain_bounds(
    const std::vector<CycleRecord>& cycles,
    const std::array<std::optional<control::GainBounds>, kJointCount>& bounds) {
  GainBoundCheck check;
  check.inside.fill(true);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    std::size_t on_bound = 0;
    for (const CycleRecord& record : cycles) {
      const std::array<double, 3> g{record.k1[j], record.k2[j], record.phi[j]};
      bool on = false;
      for (std::size_t i = 0; i < 3; ++i) {
        if (!std::isfinite(g[i])) {
          check.inside[j] = false;
          continue;
        }
        if (!bounds[j]) {
          continue;
        }
        const control::GainBounds& box = *bounds[j];
        const std::array<double, 3> lo{box.min.k1_v_per_deg, box.min.k2_v_s_per_deg,
                                       box.min.phi_v_per_deg};
        const std::array<double, 3> hi{box.max.k1_v_per_deg, box.max.k2_v_s_per_deg,
                                       box.max.phi_v_per_deg};
        const double tolerance = 1e-9 * std::max(std::abs(lo[i]), std::abs(hi[i]));
        if (g[i] < lo[i] - tolerance || g[i] > hi[i] + tolerance) {
          check.inside[j] = false;
        }
        on = on || g[i] <= lo[i] + tolerance || g[i] >= hi[i] - tolerance;
      }
      on_bound += on ? 1U : 0U;
    }
    check.time_on_bound[j] =
        cycles.empty() ? 0.0 : static_cast<double>(on_bound) / static_cast<double>(cycles.size());
  }
  return check;
}

std::array<std::optional<control::GainBounds>, kJointCount> mrac_dr_bounds(
    const JointLawParams& laws) {
  std::array<std::optional<control::GainBounds>, kJointCount> bounds;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    bounds[j] = control::effective_projection(laws[j].mrac_dr);
  }
  return bounds;
}

}  // namespace mrac::experiment
