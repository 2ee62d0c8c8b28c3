#include "mrac/control/ultimate_gain_loop.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "mrac/control/mrac_dr.hpp"

namespace mrac::control {
namespace {

// Joint 4 of the calibrated arm: paper.yaml's datasheet model, mrac-zn-tune's Ku and Tu.
constexpr NominalJointModel kNominal{34152.2, 118.68, 45.0};
constexpr double kKu = 0.2124;
constexpr double kTu = 0.104;
constexpr ReferenceModelParams kConfigured{16.5, 0.9103, InputHold::kFirstOrder};

UltimateGainLoopParams loop(double gain_fraction, double max_bandwidth_fraction) {
  UltimateGainLoopParams p;
  p.gain_fraction = gain_fraction;
  p.max_bandwidth_fraction = max_bandwidth_fraction;
  p.measured = UltimateGainMeasurement{kKu, kTu};
  return p;
}

MracDrParams joint4_params() {
  MracDrParams p;
  p.mrac.reference_model = kConfigured;
  p.mrac.nominal = kNominal;
  p.mrac.adaptation.gamma1 = 6e-3;
  p.mrac.adaptation.gamma2 = 1.5e-3;
  p.mrac.adaptation.p12 = 2e-3;
  p.mrac.adaptation.p22 = 1e-3;
  p.mrac.adaptation.projection =
      GainBounds{.min = {-0.0372, -0.000918, 0.00199}, .max = {-0.00232, 0.00611, 0.0319}};
  p.disturbance_bandwidth_rad_s = 150.0;
  p.disturbance_limit_v = 3.0;
  return p;
}

TEST(UltimateGainLoop, PositionGainIsTheChosenFractionOfKu) {
  // ωn² = ρ·Ku·K0 = 0.05·0.2124·34152.2 = 362.70, below the cap 0.9·2π/0.104 = 54.4 rad/s.
  const ReferenceModelParams r =
      reference_model_from_ultimate_gain(loop(0.05, 0.9), kNominal, kConfigured);
  EXPECT_NEAR(r.natural_frequency_rad_s, std::sqrt(0.05 * kKu * 34152.2), 1e-12);
  EXPECT_NEAR(r.natural_frequency_rad_s, 19.045, 1e-3);
  const AdaptiveGains g = ideal_gains(kNominal.gain_deg_s2_per_v, kNominal.damping_per_s,
                                      r.natural_frequency_rad_s, r.damping_ratio);
  EXPECT_NEAR(g.k1_v_per_deg, -0.05 * kKu, 1e-15);
  EXPECT_NEAR(g.phi_v_per_deg, 0.05 * kKu, 1e-15);
  EXPECT_EQ(r.hold, InputHold::kFirstOrder);
}

TEST(UltimateGainLoop, BandwidthIsCappedBelowTheUltimateFrequency) {
  // √(0.5·Ku·K0) = 60.2 rad/s is above 0.7·2π/Tu = 42.29 rad/s, so the cap binds.
  const ReferenceModelParams r =
      reference_model_from_ultimate_gain(loop(0.5, 0.7), kNominal, kConfigured);
  EXPECT_NEAR(r.natural_frequency_rad_s, 0.7 * 2.0 * std::numbers::pi / kTu, 1e-12);
  const AdaptiveGains g = ideal_gains(kNominal.gain_deg_s2_per_v, kNominal.damping_per_s,
                                      r.natural_frequency_rad_s, r.damping_ratio);
  EXPECT_LT(std::abs(g.k1_v_per_deg), 0.5 * kKu);
}

TEST(UltimateGainLoop, AWrongK0LeavesThePositionGainBoundedByTheMeasurement) {
  for (double scale : {0.7, 1.0, 1.3}) {
    NominalJointModel nominal = kNominal;
    nominal.gain_deg_s2_per_v *= scale;
    for (double beta : {0.3, 0.9}) {  // cap binding and not
      const ReferenceModelParams r =
          reference_model_from_ultimate_gain(loop(0.05, beta), nominal, kConfigured);
      const AdaptiveGains g = ideal_gains(nominal.gain_deg_s2_per_v, nominal.damping_per_s,
                                          r.natural_frequency_rad_s, r.damping_ratio);
      EXPECT_LE(std::abs(g.k1_v_per_deg), 0.05 * kKu * (1.0 + 1e-12)) << scale << " " << beta;
      EXPECT_LE(r.natural_frequency_rad_s, beta * 2.0 * std::numbers::pi / kTu * (1.0 + 1e-12));
    }
  }
}

TEST(UltimateGainLoop, NeverAsksForPositiveVelocityFeedback) {
  // ξ = 0.9103 at ωn = 19.0 gives 2ξωn = 34.7 < a0 = 118.7: ξ is raised to a0/(2ωn), k2 = 0.
  const ReferenceModelParams r =
      reference_model_from_ultimate_gain(loop(0.05, 0.9), kNominal, kConfigured);
  EXPECT_NEAR(2.0 * r.damping_ratio * r.natural_frequency_rad_s, kNominal.damping_per_s, 1e-9);
  // A ξ that already damps more is kept.
  UltimateGainLoopParams damped = loop(0.05, 0.9);
  damped.damping_ratio = 4.0;
  EXPECT_DOUBLE_EQ(reference_model_from_ultimate_gain(damped, kNominal, kConfigured).damping_ratio,
                   4.0);
}

TEST(UltimateGainLoop, OffGivesTheConfiguredModelAndParamsUnchanged) {
  const ReferenceModelParams r =
      reference_model_from_ultimate_gain(loop(0.0, 0.5), kNominal, kConfigured);
  EXPECT_DOUBLE_EQ(r.natural_frequency_rad_s, 16.5);
  EXPECT_DOUBLE_EQ(r.damping_ratio, 0.9103);
  const MracDrParams p = joint4_params();
  const MracDrParams q = resolved(p);
  EXPECT_DOUBLE_EQ(q.mrac.reference_model.natural_frequency_rad_s, 16.5);
  EXPECT_DOUBLE_EQ(q.mrac.adaptation.projection->min.k1_v_per_deg, -0.0372);
  EXPECT_DOUBLE_EQ(q.mrac.adaptation.projection->max.k2_v_s_per_deg, 0.00611);
}

TEST(UltimateGainLoop, BoxBoundsTheAdaptedGainsByTheMeasurement) {
  UltimateGainLoopParams p = loop(0.2, 0.7);
  p.max_gain_fraction = 0.3;
  p.velocity_gain_fraction = 0.1;
  const ReferenceModelParams r = reference_model_from_ultimate_gain(p, kNominal, kConfigured);
  const AdaptiveGains g = ideal_gains(kNominal.gain_deg_s2_per_v, kNominal.damping_per_s,
                                      r.natural_frequency_rad_s, r.damping_ratio);
  const GainBounds box = ultimate_gain_box(p, kNominal, r);
  // k1* = −ρ·Ku = −0.0425 (the cap 42.3 rad/s does not bind); 4·k1* = −0.170 is beyond
  // −κ·Ku = −0.0637, which bounds it.
  EXPECT_NEAR(g.k1_v_per_deg, -0.2 * kKu, 1e-15);
  EXPECT_DOUBLE_EQ(box.min.k1_v_per_deg, -0.3 * kKu);
  EXPECT_DOUBLE_EQ(box.max.k1_v_per_deg, 0.25 * g.k1_v_per_deg);
  const double width = 0.1 * kKu * kTu / (2.0 * std::numbers::pi);  // 3.52e-4 V s/deg
  EXPECT_NEAR(box.max.k2_v_s_per_deg - box.min.k2_v_s_per_deg, 2.0 * width, 1e-15);
  EXPECT_NEAR(box.min.k2_v_s_per_deg, g.k2_v_s_per_deg - width, 1e-15);
  EXPECT_DOUBLE_EQ(box.min.phi_v_per_deg, 0.25 * g.phi_v_per_deg);
  EXPECT_DOUBLE_EQ(box.max.phi_v_per_deg, 4.0 * g.phi_v_per_deg);
}

TEST(UltimateGainLoop, MracDrStartsFromTheRulesModelAndBox) {
  MracDrParams p = joint4_params();
  p.loop_from_ultimate_gain = loop(0.5, 0.7);
  auto law = MracDr::create(p, 0.01);
  ASSERT_TRUE(law.has_value()) << law.error().message;

  const ReferenceModelParams expected =
      reference_model_from_ultimate_gain(p.loop_from_ultimate_gain, kNominal, kConfigured);
  EXPECT_DOUBLE_EQ(law->params().mrac.reference_model.natural_frequency_rad_s,
                   expected.natural_frequency_rad_s);
  const AdaptiveGains g = law->gains();
  EXPECT_NEAR(g.k1_v_per_deg,
              -expected.natural_frequency_rad_s * expected.natural_frequency_rad_s / 34152.2,
              1e-12);
  EXPECT_NEAR(g.k2_v_s_per_deg, 0.0, 1e-15);  // ξ raised to a0/(2ωn)
  ASSERT_TRUE(law->projection().has_value());
  const GainBounds box = ultimate_gain_box(p.loop_from_ultimate_gain, kNominal, expected);
  EXPECT_DOUBLE_EQ(law->projection()->min.k1_v_per_deg, box.min.k1_v_per_deg);
  EXPECT_DOUBLE_EQ(law->projection()->max.k2_v_s_per_deg, box.max.k2_v_s_per_deg);
  // Resolving twice changes nothing (MracDr keeps the resolved parameters).
  const MracDrParams twice = resolved(law->params());
  EXPECT_DOUBLE_EQ(twice.mrac.reference_model.damping_ratio,
                   law->params().mrac.reference_model.damping_ratio);
  EXPECT_DOUBLE_EQ(twice.mrac.adaptation.projection->min.phi_v_per_deg, box.min.phi_v_per_deg);
}

TEST(UltimateGainLoop, CommissioningConfidenceDoesNotReplaceTheRulesBox) {
  MracDrParams p = joint4_params();
  p.loop_from_ultimate_gain = loop(0.5, 0.7);
  p.confidence = {.gain_stderr_deg_s2_per_v = 500.0, .damping_stderr_per_s = 5.0};
  p.confidence_box.sigmas = 4.0;
  const std::optional<GainBounds> box = effective_projection(p);
  ASSERT_TRUE(box.has_value());
  const MracDrParams r = resolved(p);
  EXPECT_DOUBLE_EQ(box->min.k2_v_s_per_deg, r.mrac.adaptation.projection->min.k2_v_s_per_deg);
}

TEST(UltimateGainLoop, ValidationNamesTheProblem) {
  UltimateGainLoopParams no_measurement = loop(0.2, 0.5);
  no_measurement.measured.reset();
  auto missing = validate(no_measurement);
  ASSERT_FALSE(missing.has_value());
  EXPECT_NE(missing.error().message.find("measured_ultimate_gain_v_per_deg"), std::string::npos)
      << missing.error().message;

  auto too_large = validate(loop(1.5, 0.5));
  ASSERT_FALSE(too_large.has_value());
  EXPECT_NE(too_large.error().message.find("gain_fraction: 1.5"), std::string::npos)
      << too_large.error().message;

  UltimateGainLoopParams bad_period = loop(0.2, 0.5);
  bad_period.measured->period_s = -0.1;
  auto period = validate(bad_period);
  ASSERT_FALSE(period.has_value());
  EXPECT_NE(period.error().message.find("measured_ultimate_period_s"), std::string::npos);

  UltimateGainLoopParams off = loop(0.0, 0.5);
  off.measured.reset();
  EXPECT_TRUE(validate(off).has_value());  // off needs no measurement

  MracDrParams p = joint4_params();
  p.loop_from_ultimate_gain = no_measurement;
  auto law = MracDr::create(p, 0.01);
  ASSERT_FALSE(law.has_value());
  EXPECT_NE(law.error().message.find("loop_from_ultimate_gain"), std::string::npos);
}

}  // namespace
}  // namespace mrac::control
