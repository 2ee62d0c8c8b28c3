#include "mrac/experiment/commissioning.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "mrac/sim/arm.hpp"

namespace mrac::experiment {

ident::JointCommissioningParams joint_commissioning_params(const CommissioningSpec& spec,
                                                           int joint_index) {
  ident::JointCommissioningParams params;
  params.excitation.bounds = spec.bounds;
  params.excitation.duration_s = spec.excitation_s;
  params.excitation.start_s =
      spec.settle_s + (spec.sequential ? joint_index * spec.excitation_s : 0.0);
  constexpr std::uint64_t kSeedStride = 0x9E3779B97F4A7C15U;
  params.excitation.seed = spec.seed * kSeedStride + static_cast<std::uint64_t>(joint_index + 1);
  params.estimator = spec.estimator;
  params.estimator.period_s = spec.control_period_s;
  params.estimator.drive_lag_s = spec.drive_lag_s[static_cast<std::size_t>(joint_index)];
  return params;
}

double commissioning_duration_s(const CommissioningSpec& spec) noexcept {
  return 2.0 * spec.settle_s + (spec.sequential ? kJointCount : 1) * spec.excitation_s;
}

Result<ArmModels> commission_in_process(const sim::ArmModel& arm_model,
                                        const CommissioningSpec& spec) {
  if (!(std::isfinite(spec.control_period_s) && spec.control_period_s > 0.0)) {
    return fail("control_period_s: " + std::to_string(spec.control_period_s) + " must be > 0");
  }
  if (!(std::isfinite(spec.settle_s) && spec.settle_s >= 0.0)) {
    return fail("settle_s: " + std::to_string(spec.settle_s) + " must be >= 0");
  }
  std::vector<ident::JointCommissioner> joints;
  joints.reserve(kJointCount);
  for (int j = 0; j < kJointCount; ++j) {
    auto joint = ident::JointCommissioner::create(j + 1, joint_commissioning_params(spec, j));
    if (!joint) {
      return std::unexpected(joint.error());
    }
    joints.push_back(std::move(*joint));
  }

  sim::Arm arm(arm_model);
  for (int j = 0; j < kJointCount; ++j) {
    arm.set_brake(j, false);
  }
  const double period_s = spec.control_period_s;
  const auto last_cycle =
      static_cast<std::int64_t>(std::llround(commissioning_duration_s(spec) / period_s));
  std::array<double, kJointCount> position_deg{};
  std::array<double, kJointCount> voltage_v{};
  for (std::int64_t n = 0; n <= last_cycle; ++n) {
    const double t_s = static_cast<double>(n) * period_s;
    for (int j = 0; j < kJointCount; ++j) {
      const auto i = static_cast<std::size_t>(j);
      position_deg[i] =
          static_cast<double>(arm.encoder_counts(j)) * arm_model.joints[i].encoder_resolution_deg;
    }
    const ident::JointsCycle cycle = ident::step_joints(joints, t_s, position_deg, voltage_v);
    for (int j = 0; j < kJointCount; ++j) {
      arm.set_command_v(j, voltage_v[static_cast<std::size_t>(j)]);  // all 0 V on an abort
    }
    if (cycle.aborted >= 0) {
      return fail("joint " + std::to_string(cycle.aborted + 1) + ": aborted at t = " +
                  std::to_string(t_s) + " s: " + ident::to_string(cycle.status));
    }
    arm.advance(period_s);
  }

  ArmModels models;
  for (int j = 0; j < kJointCount; ++j) {
    auto model = joints[static_cast<std::size_t>(j)].estimate();
    if (!model) {
      return std::unexpected(model.error());
    }
    models[static_cast<std::size_t>(j)] = *model;
  }
  return models;
}

control::GainBounds projection_around(const control::NominalJointModel& nominal,
                                      const control::ReferenceModelParams& reference) noexcept {
  const double wn2 = reference.natural_frequency_rad_s * reference.natural_frequency_rad_s;
  const double gain = nominal.gain_deg_s2_per_v;
  const double stiffness = std::max(0.0, nominal.gravity_stiffness_per_s2);
  const double damping =
      nominal.damping_per_s - 2.0 * reference.damping_ratio * reference.natural_frequency_rad_s;
  // paper.yaml's ±120/s, widened to ±a for a heavily damped joint (room for a ±30% error of a).
  const double margin_per_s = std::max(120.0, nominal.damping_per_s);
  return {.min = {.k1_v_per_deg = -4.0 * (wn2 + stiffness) / gain,
                  .k2_v_s_per_deg = (damping - margin_per_s) / gain,
                  .phi_v_per_deg = 0.25 * wn2 / gain},
          .max = {.k1_v_per_deg = -0.25 * wn2 / gain,
                  .k2_v_s_per_deg = (damping + margin_per_s) / gain,
                  .phi_v_per_deg = 4.0 * wn2 / gain}};
}

JointLawParams with_commissioned_nominal(JointLawParams laws, const ArmModels& models) {
  for (std::size_t j = 0; j < laws.size(); ++j) {
    const ident::JointModelEstimate& m = models[j].model;
    const control::NominalJointModel nominal{
        .gain_deg_s2_per_v = m.gain_deg_s2_per_v.value,
        .damping_per_s = m.damping_per_s.value,
        .gravity_stiffness_per_s2 = m.gravity_stiffness_per_s2.value};
    laws[j].mrac.nominal = nominal;
    control::MracParams& mrac_dr = laws[j].mrac_dr.mrac;
    mrac_dr.nominal = nominal;
    if (mrac_dr.adaptation.projection) {
      mrac_dr.adaptation.projection = projection_around(nominal, mrac_dr.reference_model);
    }
  }
  return laws;
}

}  // namespace mrac::experiment
