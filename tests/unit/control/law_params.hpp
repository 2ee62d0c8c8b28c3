#pragma once
// Parameters of every law for one joint (joint 2 of Table 1 and its nominal model), for the
// tests and the benchmark that do not read deploy/control/paper.yaml.
#include "mrac/control/joint_law.hpp"

namespace mrac::control::testing {

inline LawParams joint2_params() {
  LawParams p;
  p.pid.gains = {0.17, 0.0, 0.004};
  p.pid.derivative_filter_time_constant_s = 0.005;
  p.tde_ntsm = {.inertia_v_s2_per_deg = 9.1e-5,
                .exponent_a = 21,
                .exponent_b = 19,
                .surface_gain_c = 0.08,
                .switching_gain_deg_s2 = 180.0,
                .boundary_layer_deg = 4.0};
  p.mrac.reference_model = {16.5, 0.9103};
  p.mrac.nominal = {5015.0, 30.6};
  p.mrac.adaptation.gamma1 = 1e-3;
  p.mrac.adaptation.gamma2 = 5e-4;
  p.mrac.adaptation.p12 = 6e-3;
  p.mrac.adaptation.p22 = 8e-4;
  p.mrac_dr.mrac = p.mrac;
  p.mrac_dr.mrac.reference_model.hold = InputHold::kFirstOrder;
  p.mrac_dr.mrac.adaptation.freeze_on_saturation = true;
  p.mrac_dr.mrac.adaptation.sigma_leakage = 1.0;
  p.mrac_dr.mrac.adaptation.projection =
      GainBounds{.min = {-0.2, -0.03, 0.01}, .max = {-0.01, 0.03, 0.2}};
  p.mrac_dr.disturbance_bandwidth_rad_s = 150.0;
  p.mrac_dr.disturbance_limit_v = 3.0;
  p.mrac_dr.adaptation_filter_time_constant_s = 0.02;
  return p;
}

inline constexpr LawId kAllLaws[] = {LawId::kPid, LawId::kTdeNtsm, LawId::kMrac, LawId::kMracDr};

}  // namespace mrac::control::testing
