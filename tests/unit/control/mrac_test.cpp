#include "mrac/control/mrac.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <tuple>

#include "lti_plant.hpp"

namespace mrac::control {
namespace {

constexpr double kOmega = 16.5;
constexpr double kDamping = 0.9103;
constexpr double kGain = 6600.0;  // joint 1's nominal model
constexpr double kPlantDamping = 77.0;

MracParams params(InitialGains initial = InitialGains::kNominal) {
  MracParams p;
  p.reference_model = {kOmega, kDamping};
  p.nominal = {kGain, kPlantDamping};
  p.adaptation.gamma1 = 5e-3;  // joint 1 of Table 1
  p.adaptation.gamma2 = 1e-3;
  p.adaptation.p12 = 2e-2;
  p.adaptation.p22 = 5e-3;
  p.adaptation.initial_gains = initial;
  return p;
}

Mrac make(const MracParams& p, double period_s) {
  auto law = Mrac::create(p, period_s);
  EXPECT_TRUE(law.has_value()) << law.error().message;
  return *law;
}

TEST(IdealGains, MatchReferenceModelForNominalPlant) {
  const AdaptiveGains gains = ideal_gains(kGain, kPlantDamping, kOmega, kDamping);

  EXPECT_DOUBLE_EQ(gains.k1_v_per_deg, -kOmega * kOmega / kGain);
  EXPECT_DOUBLE_EQ(gains.k2_v_s_per_deg, (kPlantDamping - 2.0 * kDamping * kOmega) / kGain);
  EXPECT_DOUBLE_EQ(gains.phi_v_per_deg, kOmega * kOmega / kGain);
  // eq. (7): A + b·k = Am, i.e. −a + K·k2 = −2ξωn and K·k1 = −ωn².
  EXPECT_NEAR(-kPlantDamping + kGain * gains.k2_v_s_per_deg, -2.0 * kDamping * kOmega, 1e-12);
  EXPECT_NEAR(kGain * gains.k1_v_per_deg, -kOmega * kOmega, 1e-12);
}

TEST(IdealGains, IncludeTheLinearisedGravityOfEquation4) {
  // Joint 2 upright, by hand: K = 5000 deg/s^2/V, a = 30 /s, g_s = 26 /s^2, ωn = 16.5 rad/s,
  // ξ = 0.9103: k1 = −(272.25 + 26)/5000 = −0.05965, k2 = (30 − 30.03990)/5000 = −7.98e−6,
  // φ = 272.25/5000 = 0.05445.
  const NominalJointModel joint2{
      .gain_deg_s2_per_v = 5000.0, .damping_per_s = 30.0, .gravity_stiffness_per_s2 = 26.0};

  const AdaptiveGains gains = ideal_gains(joint2, kOmega, kDamping);

  EXPECT_NEAR(gains.k1_v_per_deg, -0.05965, 1e-12);
  EXPECT_NEAR(gains.k2_v_s_per_deg, -7.98e-6, 1e-12);
  EXPECT_NEAR(gains.phi_v_per_deg, 0.05445, 1e-12);
  // θ̈ = −a·θ̇ + g_s·θ + K·(k1·θ + k2·θ̇ + φ·r) has the reference model's poles.
  EXPECT_NEAR(26.0 + 5000.0 * gains.k1_v_per_deg, -kOmega * kOmega, 1e-9);
  EXPECT_NEAR(-30.0 + 5000.0 * gains.k2_v_s_per_deg, -2.0 * kDamping * kOmega, 1e-9);
  // Without gravity it is the textbook formula.
  const AdaptiveGains flat =
      ideal_gains({.gain_deg_s2_per_v = 5000.0, .damping_per_s = 30.0}, kOmega, kDamping);
  EXPECT_DOUBLE_EQ(flat.k1_v_per_deg, ideal_gains(5000.0, 30.0, kOmega, kDamping).k1_v_per_deg);
}

TEST(Mrac, NominalInitialGainsCancelTheGravityStiffness) {
  MracParams p = params(InitialGains::kNominal);
  p.nominal.gravity_stiffness_per_s2 = 40.0;

  const Mrac law = make(p, 0.01);

  EXPECT_DOUBLE_EQ(law.gains().k1_v_per_deg, -(kOmega * kOmega + 40.0) / kGain);
  EXPECT_DOUBLE_EQ(law.gains().phi_v_per_deg, kOmega * kOmega / kGain);
}

TEST(Mrac, StartsFromConfiguredInitialGains) {
  const Mrac nominal = make(params(InitialGains::kNominal), 0.01);
  const Mrac zero = make(params(InitialGains::kZero), 0.01);

  EXPECT_DOUBLE_EQ(nominal.gains().k1_v_per_deg, -kOmega * kOmega / kGain);
  EXPECT_DOUBLE_EQ(zero.gains().k1_v_per_deg, 0.0);
  EXPECT_DOUBLE_EQ(zero.gains().phi_v_per_deg, 0.0);
}

TEST(Mrac, FirstStepIsEquation9WithInitialGains) {
  Mrac law = make(params(), 0.01);
  const MeasurementDeg x{2.0, 3.0};
  const SetpointDeg setpoint{5.0, 1.0, 0.5};

  const LawOutput out = law.step(x, setpoint, 0.01);

  const AdaptiveGains g = ideal_gains(kGain, kPlantDamping, kOmega, kDamping);
  const double r = inverse_reference_input(setpoint, kOmega, kDamping);
  EXPECT_NEAR(out.voltage_v, g.k1_v_per_deg * 2.0 + g.k2_v_s_per_deg * 3.0 + g.phi_v_per_deg * r,
              1e-15);
  EXPECT_FALSE(out.saturated);
  // The reference model starts at the measured state, so e = 0 and the gains hold.
  EXPECT_DOUBLE_EQ(law.gains().k1_v_per_deg, g.k1_v_per_deg);
}

TEST(Mrac, AdaptationIsForwardEulerOfEquation12) {
  const double dt = 0.01;
  Mrac law = make(params(), dt);
  law.step({0.0, 0.0}, {}, dt);  // reference model starts at rest at 0
  const AdaptiveGains before = law.gains();

  const MeasurementDeg x{1.0, 4.0};
  const SetpointDeg setpoint{0.0, 0.0, 0.0};
  law.step(x, setpoint, dt);

  // xm stays at 0 with r = 0, so e = x and s = p12·1 + p22·4.
  const double s = 2e-2 * 1.0 + 5e-3 * 4.0;
  EXPECT_NEAR(law.gains().k1_v_per_deg, before.k1_v_per_deg - 5e-3 * s * 1.0 * dt, 1e-15);
  EXPECT_NEAR(law.gains().k2_v_s_per_deg, before.k2_v_s_per_deg - 5e-3 * s * 4.0 * dt, 1e-15);
  EXPECT_NEAR(law.gains().phi_v_per_deg, before.phi_v_per_deg, 1e-15);  // r = 0
}

// The gains converge to k*, φ* of a known LTI plant under a persistently exciting reference.
// Discrete time leaves an O(T) bias (about 1% at T = 0.5 ms, halving with T).
TEST(Mrac, GainsConvergeToIdealOnLtiPlant) {
  const double dt = 0.0005;
  MracParams p = params(InitialGains::kZero);
  p.adaptation.gamma1 = 2e-2;
  p.adaptation.gamma2 = 2e-2;
  Mrac law = make(p, dt);
  testing::LtiPlant plant(kGain, kPlantDamping, dt, 0.0, testing::VelocitySignal::kExact);
  const testing::SineSum reference{{{20.0, 0.4}, {10.0, 2.0}}};

  for (int k = 0; k < 240'000; ++k) {
    const LawOutput out = law.step(plant.measure(), reference.at(k * dt), dt);
    plant.advance(out.voltage_v);
  }

  const AdaptiveGains ideal = ideal_gains(kGain, kPlantDamping, kOmega, kDamping);
  const AdaptiveGains gains = law.gains();
  EXPECT_NEAR(gains.k1_v_per_deg, ideal.k1_v_per_deg, 0.02 * std::abs(ideal.k1_v_per_deg));
  EXPECT_NEAR(gains.k2_v_s_per_deg, ideal.k2_v_s_per_deg, 0.02 * std::abs(ideal.k2_v_s_per_deg));
  EXPECT_NEAR(gains.phi_v_per_deg, ideal.phi_v_per_deg, 0.02 * std::abs(ideal.phi_v_per_deg));
}

// Regulation at θd = 0 against a constant disturbance: e never vanishes, so eq. (12) drives k̂1
// without bound (k̂1̇ = −γ1·p12·θ² < 0 for ever).
struct DriftRun {
  AdaptiveGains at_half;
  AdaptiveGains at_end;
  double worst_k1_v_per_deg = 0.0;
  double worst_bound_violation = 0.0;
};

DriftRun run_constant_disturbance(const MracParams& p) {
  const double dt = 0.001;
  Mrac law = make(p, dt);
  testing::LtiPlant plant(kGain, kPlantDamping, dt, 0.0, testing::VelocitySignal::kExact);
  DriftRun run;
  const int steps = 200'000;
  for (int k = 0; k < steps; ++k) {
    const LawOutput out = law.step(plant.measure(), {}, dt);
    plant.advance(out.voltage_v, 2000.0);
    const AdaptiveGains g = law.gains();
    run.worst_k1_v_per_deg = std::min(run.worst_k1_v_per_deg, g.k1_v_per_deg);
    if (p.adaptation.projection) {
      const GainBounds& b = *p.adaptation.projection;
      for (const auto& [value, low, high] :
           {std::tuple{g.k1_v_per_deg, b.min.k1_v_per_deg, b.max.k1_v_per_deg},
            {g.k2_v_s_per_deg, b.min.k2_v_s_per_deg, b.max.k2_v_s_per_deg},
            {g.phi_v_per_deg, b.min.phi_v_per_deg, b.max.phi_v_per_deg}}) {
        run.worst_bound_violation =
            std::max({run.worst_bound_violation, low - value, value - high});
      }
    }
    if (k == steps / 2) {
      run.at_half = g;
    }
  }
  run.at_end = law.gains();
  return run;
}

MracParams drift_params() {
  MracParams p = params();
  p.adaptation.gamma1 = 1.0;
  p.adaptation.gamma2 = 1.0;
  return p;
}

TEST(Mrac, ConstantDisturbanceMakesPlainGainsDrift) {
  const DriftRun run = run_constant_disturbance(drift_params());

  const double k1_ideal = -kOmega * kOmega / kGain;
  EXPECT_LT(run.at_end.k1_v_per_deg, 5.0 * k1_ideal);
  EXPECT_LT(run.at_end.k1_v_per_deg, 1.1 * run.at_half.k1_v_per_deg);  // still drifting
}

TEST(Mrac, SigmaModificationKeepsGainsBounded) {
  MracParams p = drift_params();
  p.adaptation.sigma_leakage = 10.0;

  const DriftRun run = run_constant_disturbance(p);

  const double k1_ideal = -kOmega * kOmega / kGain;
  EXPECT_GT(run.worst_k1_v_per_deg, 2.5 * k1_ideal);
  EXPECT_NEAR(run.at_end.k1_v_per_deg, run.at_half.k1_v_per_deg,
              0.001 * std::abs(run.at_half.k1_v_per_deg));  // settled, not drifting
}

TEST(Mrac, ProjectionKeepsGainsWithinBounds) {
  MracParams p = drift_params();
  const AdaptiveGains ideal = ideal_gains(kGain, kPlantDamping, kOmega, kDamping);
  p.adaptation.projection =
      GainBounds{.min = {2.0 * ideal.k1_v_per_deg, -0.01, 0.5 * ideal.phi_v_per_deg},
                 .max = {0.5 * ideal.k1_v_per_deg, 0.01, 2.0 * ideal.phi_v_per_deg}};

  const DriftRun run = run_constant_disturbance(p);

  EXPECT_LE(run.worst_bound_violation, 0.0);
  EXPECT_DOUBLE_EQ(run.at_end.k1_v_per_deg, 2.0 * ideal.k1_v_per_deg);  // held at the bound
}

TEST(Mrac, RejectsInitialGainsOutsideProjection) {
  MracParams p = params();
  p.adaptation.projection = GainBounds{.min = {-0.01, -0.01, 0.0}, .max = {0.0, 0.01, 0.1}};

  auto law = Mrac::create(p, 0.01);

  ASSERT_FALSE(law.has_value());
  EXPECT_NE(law.error().message.find("outside the projection bounds"), std::string::npos);
}

// A 60° setpoint step saturates the ±5 V command for several cycles.
int count_saturated_steps_with_changing_gains(bool freeze) {
  const double dt = 0.01;
  MracParams p = params();
  p.adaptation.freeze_on_saturation = freeze;
  Mrac law = make(p, dt);
  testing::LtiPlant plant(kGain, kPlantDamping, dt);
  law.step(plant.measure(), {}, dt);
  int saturated_and_changed = 0;
  int saturated = 0;
  for (int k = 1; k < 200; ++k) {
    const AdaptiveGains before = law.gains();
    const LawOutput out = law.step(plant.measure(), {60.0, 0.0, 0.0}, dt);
    plant.advance(out.voltage_v);
    if (out.saturated) {
      ++saturated;
      const AdaptiveGains after = law.gains();
      saturated_and_changed += (after.k1_v_per_deg != before.k1_v_per_deg ||
                                after.phi_v_per_deg != before.phi_v_per_deg);
    }
  }
  EXPECT_GT(saturated, 3);
  return saturated_and_changed;
}

TEST(Mrac, FreezeOnSaturationHoldsGainsWhileSaturated) {
  EXPECT_GT(count_saturated_steps_with_changing_gains(false), 3);
  EXPECT_EQ(count_saturated_steps_with_changing_gains(true), 0);
}

TEST(Mrac, OutputIsClampedToVoltageLimit) {
  MracParams p = params();
  p.voltage_limit_v = 2.0;
  Mrac law = make(p, 0.01);
  law.step({0.0, 0.0}, {}, 0.01);

  const LawOutput out = law.step({0.0, 0.0}, {500.0, 0.0, 0.0}, 0.01);

  EXPECT_DOUBLE_EQ(out.voltage_v, 2.0);
  EXPECT_TRUE(out.saturated);
}

TEST(Mrac, ResetReturnsToInitialGainsAndRestartsReferenceModel) {
  const double dt = 0.01;
  Mrac law = make(params(), dt);
  Mrac fresh = make(params(), dt);
  testing::LtiPlant plant(kGain, kPlantDamping, dt);
  const testing::SineSum reference{{{30.0, 0.1}}};
  for (int k = 0; k < 300; ++k) {
    plant.advance(law.step(plant.measure(), reference.at(k * dt), dt).voltage_v, 300.0);
  }
  ASSERT_NE(law.gains().k1_v_per_deg, fresh.gains().k1_v_per_deg);

  law.reset();

  EXPECT_DOUBLE_EQ(law.gains().k1_v_per_deg, fresh.gains().k1_v_per_deg);
  EXPECT_DOUBLE_EQ(law.gains().phi_v_per_deg, fresh.gains().phi_v_per_deg);
  const MeasurementDeg x{3.0, -2.0};
  const SetpointDeg setpoint{4.0, 1.0, 0.0};
  EXPECT_DOUBLE_EQ(law.step(x, setpoint, dt).voltage_v, fresh.step(x, setpoint, dt).voltage_v);
}

TEST(Mrac, DiagnosticsReportGainsReferenceAndError) {
  Mrac law = make(params(), 0.01);

  law.step({1.0, 2.0}, {1.5, 0.0, 0.0}, 0.01);

  const LawDiagnostics d = law.diagnostics();
  EXPECT_DOUBLE_EQ(d.k1, law.gains().k1_v_per_deg);
  EXPECT_DOUBLE_EQ(d.reference_position_deg, 1.0);  // starts at the measured state
  EXPECT_DOUBLE_EQ(d.reference_velocity_deg_s, 2.0);
  EXPECT_DOUBLE_EQ(d.tracking_error_deg, 0.5);
  EXPECT_DOUBLE_EQ(d.disturbance_estimate, 0.0);
}

TEST(Mrac, RejectsBadParameters) {
  MracParams p = params();
  p.adaptation.gamma1 = -1.0;
  auto law = Mrac::create(p, 0.01);
  ASSERT_FALSE(law.has_value());
  EXPECT_NE(law.error().message.find("gamma1"), std::string::npos);

  p = params();
  p.nominal.gain_deg_s2_per_v = 0.0;
  EXPECT_FALSE(Mrac::create(p, 0.01).has_value());
}

}  // namespace
}  // namespace mrac::control
