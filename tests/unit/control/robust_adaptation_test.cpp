// The robust modifications of the adaptation (docs/mrac_dr.md): e-modification, the normalised
// gradient, leakage towards a prior, a scaled start, the noise dead zone and the confidence box.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "lti_plant.hpp"
#include "mrac/control/adaptive_gains.hpp"
#include "mrac/control/confidence_bounds.hpp"
#include "mrac/control/mrac.hpp"
#include "mrac/control/mrac_dr.hpp"
#include "mrac/control/noise_dead_zone.hpp"

namespace mrac::control {
namespace {

constexpr double kPeriod = 0.01;

AdaptationParams rates() {
  AdaptationParams p;
  p.gamma1 = 2e-3;
  p.gamma2 = 1e-3;
  p.p12 = 6e-3;
  p.p22 = 8e-4;
  return p;
}

const AdaptiveGains kStart{-0.05, 0.002, 0.04};
const AdaptiveGains kPrior{-0.04, 0.001, 0.03};

TEST(RobustAdaptation, EModificationLeaksInProportionToTheError) {
  AdaptationParams p = rates();
  p.e_modification = 0.5;
  auto adaptation = GainAdaptation::create(p, kStart, kPrior);
  ASSERT_TRUE(adaptation.has_value()) << adaptation.error().message;
  const Eigen::Vector3d no_regressor = Eigen::Vector3d::Zero();

  adaptation->adapt(0.0, no_regressor, kPeriod, false);
  const AdaptiveGains at_zero_error = adaptation->gains();
  adaptation->adapt(-2.0, no_regressor, kPeriod, false);
  const AdaptiveGains after = adaptation->gains();

  EXPECT_DOUBLE_EQ(at_zero_error.k1_v_per_deg, kStart.k1_v_per_deg);
  // ĝ − ĝ0 shrinks by γ·ν·|s|·dt.
  const double shrink_k = 1.0 - p.gamma1 * 0.5 * 2.0 * kPeriod;
  const double shrink_phi = 1.0 - p.gamma2 * 0.5 * 2.0 * kPeriod;
  EXPECT_NEAR(after.k1_v_per_deg - kPrior.k1_v_per_deg,
              shrink_k * (kStart.k1_v_per_deg - kPrior.k1_v_per_deg), 1e-15);
  EXPECT_NEAR(after.k2_v_s_per_deg - kPrior.k2_v_s_per_deg,
              shrink_k * (kStart.k2_v_s_per_deg - kPrior.k2_v_s_per_deg), 1e-15);
  EXPECT_NEAR(after.phi_v_per_deg - kPrior.phi_v_per_deg,
              shrink_phi * (kStart.phi_v_per_deg - kPrior.phi_v_per_deg), 1e-15);
}

TEST(RobustAdaptation, SigmaLeakagePullsTowardsThePriorNotTheStart) {
  AdaptationParams p = rates();
  p.sigma_leakage = 50.0;
  auto adaptation = GainAdaptation::create(p, kStart, kPrior);
  ASSERT_TRUE(adaptation.has_value());

  for (int k = 0; k < 200000; ++k) {
    adaptation->adapt(0.0, Eigen::Vector3d::Zero(), kPeriod, false);
  }

  EXPECT_NEAR(adaptation->gains().k1_v_per_deg, kPrior.k1_v_per_deg, 1e-6);
  EXPECT_NEAR(adaptation->gains().phi_v_per_deg, kPrior.phi_v_per_deg, 1e-6);
  adaptation->reset();
  EXPECT_DOUBLE_EQ(adaptation->gains().k1_v_per_deg, kStart.k1_v_per_deg);
}

TEST(RobustAdaptation, NormalisedGradientDividesTheStepByOnePlusKappaW2) {
  AdaptationParams plain = rates();
  AdaptationParams normalised = rates();
  normalised.gradient_normalisation = 0.01;
  auto a = GainAdaptation::create(plain, kStart);
  auto b = GainAdaptation::create(normalised, kStart);
  ASSERT_TRUE(a.has_value() && b.has_value());
  const Eigen::Vector3d w{10.0, -40.0, 12.0};

  a->adapt(0.3, w, kPeriod, false);
  b->adapt(0.3, w, kPeriod, false);

  const double m2 = 1.0 + 0.01 * w.squaredNorm();
  EXPECT_NEAR(b->gains().k1_v_per_deg - kStart.k1_v_per_deg,
              (a->gains().k1_v_per_deg - kStart.k1_v_per_deg) / m2, 1e-15);
  EXPECT_NEAR(b->gains().k2_v_s_per_deg - kStart.k2_v_s_per_deg,
              (a->gains().k2_v_s_per_deg - kStart.k2_v_s_per_deg) / m2, 1e-15);
  EXPECT_NEAR(b->gains().phi_v_per_deg - kStart.phi_v_per_deg,
              (a->gains().phi_v_per_deg - kStart.phi_v_per_deg) / m2, 1e-15);
}

TEST(RobustAdaptation, InitialGainScaleScalesTheNominalStart) {
  MracParams p;
  p.reference_model = {16.5, 0.9103};
  p.nominal = {5000.0, 60.0, 26.0};
  p.adaptation = rates();
  const AdaptiveGains ideal = initial_gains(p);
  p.adaptation.initial_gain_scale = 0.3;

  const AdaptiveGains scaled = initial_gains(p);

  EXPECT_DOUBLE_EQ(scaled.k1_v_per_deg, 0.3 * ideal.k1_v_per_deg);
  EXPECT_DOUBLE_EQ(scaled.k2_v_s_per_deg, 0.3 * ideal.k2_v_s_per_deg);
  EXPECT_DOUBLE_EQ(scaled.phi_v_per_deg, 0.3 * ideal.phi_v_per_deg);
}

// White noise on a slow sine: the third difference sees the noise, not the motion.
TEST(NoiseDeadZone, MeasuresThePositionNoiseOfAMovingJoint) {
  auto zone = NoiseDeadZone::create({.width_sigmas = 3.0, .p12 = 6e-3, .p22 = 8e-4}, kPeriod);
  ASSERT_TRUE(zone.has_value()) << zone.error().message;
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.1);

  for (int k = 0; k < 6000; ++k) {
    zone->observe(30.0 * std::sin(2.0 * std::numbers::pi * k * kPeriod / 10.0) + noise(rng));
  }

  EXPECT_NEAR(zone->position_noise_deg(), 0.1, 0.01);
}

// The width formula against the standard deviation of s measured on noise alone, through the
// same Δθ/T velocity and low-pass as mrac_dr's adaptation.
TEST(NoiseDeadZone, WidthIsTheMeasuredStandardDeviationOfNoiseOnlyS) {
  const double p12 = 2e-2;
  const double p22 = 5e-3;
  const double smoothing = 1.0 - std::exp(-kPeriod / 0.02);
  auto zone = NoiseDeadZone::create(
      {.width_sigmas = 1.0, .p12 = p12, .p22 = p22, .velocity_filter_smoothing = smoothing},
      kPeriod);
  ASSERT_TRUE(zone.has_value());
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.05);
  double previous = 0.0;
  double filtered_velocity = 0.0;
  double sum_s2 = 0.0;
  int count = 0;

  for (int k = 0; k < 100000; ++k) {
    const double position = noise(rng);
    zone->observe(position);
    filtered_velocity += smoothing * ((position - previous) / kPeriod - filtered_velocity);
    previous = position;
    if (k > 100) {
      const double s = p12 * position + p22 * filtered_velocity;
      sum_s2 += s * s;
      ++count;
    }
  }

  EXPECT_NEAR(zone->width(), std::sqrt(sum_s2 / count), 0.05 * std::sqrt(sum_s2 / count));
}

TEST(NoiseDeadZone, IsZeroInsideAndContinuousOutside) {
  auto zone = NoiseDeadZone::create({.width_sigmas = 2.0, .p12 = 1.0, .p22 = 0.0}, kPeriod);
  ASSERT_TRUE(zone.has_value());
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.5);
  for (int k = 0; k < 5000; ++k) {
    zone->observe(noise(rng));
  }
  const double delta = zone->width();
  ASSERT_GT(delta, 0.5);

  EXPECT_DOUBLE_EQ(zone->apply(0.9 * delta), 0.0);
  EXPECT_DOUBLE_EQ(zone->apply(-0.9 * delta), 0.0);
  EXPECT_NEAR(zone->apply(delta + 0.25), 0.25, 1e-12);
  EXPECT_NEAR(zone->apply(-delta - 0.25), -0.25, 1e-12);
  zone->reset();
  EXPECT_DOUBLE_EQ(zone->width(), 0.0);
}

TEST(NoiseDeadZone, RejectsBadParameters) {
  EXPECT_FALSE(NoiseDeadZone::create({.width_sigmas = -1.0, .p12 = 1.0}, kPeriod).has_value());
  EXPECT_FALSE(NoiseDeadZone::create({.width_sigmas = 1.0, .p12 = 1.0,
                                      .velocity_filter_smoothing = 0.0},
                                     kPeriod)
                   .has_value());
  EXPECT_FALSE(NoiseDeadZone::create({.width_sigmas = 1.0, .p12 = 1.0}, 0.0).has_value());
}

// Every plant within the box of K, a and g_s has its ideal gains inside the bounds.
TEST(ConfidenceBounds, HoldTheIdealGainsOfEveryPlausiblePlant) {
  const ReferenceModelParams reference{16.5, 0.9103};
  const NominalJointModel nominal{8000.0, 32.0, 26.0};
  const GainBounds box =
      confidence_bounds(nominal, 400.0, 2.0, reference, {.sigmas = 3.0, .min_relative_width = 0.0});

  for (double k : {8000.0 - 1200.0, 8000.0, 8000.0 + 1200.0}) {
    for (double a : {26.0, 32.0, 38.0}) {
      for (double g : {0.0, 26.0, 52.0}) {
        const AdaptiveGains ideal = ideal_gains({k, a, g}, 16.5, 0.9103);
        EXPECT_GE(ideal.k1_v_per_deg, box.min.k1_v_per_deg - 1e-15);
        EXPECT_LE(ideal.k1_v_per_deg, box.max.k1_v_per_deg + 1e-15);
        EXPECT_GE(ideal.k2_v_s_per_deg, box.min.k2_v_s_per_deg - 1e-15);
        EXPECT_LE(ideal.k2_v_s_per_deg, box.max.k2_v_s_per_deg + 1e-15);
        EXPECT_GE(ideal.phi_v_per_deg, box.min.phi_v_per_deg - 1e-15);
        EXPECT_LE(ideal.phi_v_per_deg, box.max.phi_v_per_deg + 1e-15);
      }
    }
  }
  // φ = ωn²/K at the extremes of K.
  EXPECT_NEAR(box.max.phi_v_per_deg, 16.5 * 16.5 / 6800.0, 1e-12);
  EXPECT_NEAR(box.min.phi_v_per_deg, 16.5 * 16.5 / 9200.0, 1e-12);
}

TEST(ConfidenceBounds, ASmallStandardErrorIsWidenedToTheFloor) {
  const ReferenceModelParams reference{16.5, 0.9103};
  const NominalJointModel nominal{8000.0, 32.0, 0.0};
  const GainBounds tight =
      confidence_bounds(nominal, 1.0, 0.01, reference, {.sigmas = 3.0, .min_relative_width = 0.25});

  EXPECT_NEAR(tight.max.phi_v_per_deg, 16.5 * 16.5 / 6000.0, 1e-12);
  EXPECT_NEAR(tight.min.phi_v_per_deg, 16.5 * 16.5 / 10000.0, 1e-12);
}

MracDrParams mrac_dr_params() {
  MracDrParams p;
  p.mrac.reference_model = {16.5, 0.9103, InputHold::kFirstOrder};
  p.mrac.nominal = {5015.0, 30.6};
  p.mrac.adaptation = rates();
  p.mrac.adaptation.freeze_on_saturation = true;
  p.disturbance_bandwidth_rad_s = 150.0;
  p.disturbance_limit_v = 3.0;
  p.adaptation_filter_time_constant_s = 0.02;
  return p;
}

TEST(MracDrRobust, ConfidenceBoxReplacesTheConfiguredOneOnlyWhenKnown) {
  MracDrParams p = mrac_dr_params();
  p.mrac.adaptation.projection = GainBounds{.min = {-1, -1, -1}, .max = {1, 1, 1}};
  p.confidence_box.sigmas = 3.0;
  EXPECT_DOUBLE_EQ(effective_projection(p)->max.phi_v_per_deg, 1.0);  // stderr unknown

  p.confidence.gain_stderr_deg_s2_per_v = 100.0;
  p.confidence.damping_stderr_per_s = 1.0;

  const auto box = effective_projection(p);
  ASSERT_TRUE(box.has_value());
  EXPECT_LT(box->max.phi_v_per_deg, 0.1);
  EXPECT_GT(box->max.phi_v_per_deg, ideal_gains(p.mrac.nominal, 16.5, 0.9103).phi_v_per_deg);
}

TEST(MracDrRobust, AStartOutsideTheConfidenceBoxBeginsOnItsBoundary) {
  MracDrParams p = mrac_dr_params();
  p.mrac.adaptation.initial_gain_scale = 3.0;
  p.confidence = {.gain_stderr_deg_s2_per_v = 100.0, .damping_stderr_per_s = 1.0};
  p.confidence_box = {.sigmas = 3.0, .min_relative_width = 0.25};

  auto law = MracDr::create(p, kPeriod);

  ASSERT_TRUE(law.has_value()) << law.error().message;
  EXPECT_DOUBLE_EQ(law->gains().phi_v_per_deg, effective_projection(p)->max.phi_v_per_deg);
}

// σ = 0.1° position noise on the nominal plant at rest: without a dead zone the gains wander,
// with a 3σ dead zone they stay (almost) where they started.
TEST(MracDrRobust, DeadZoneStopsTheNoiseDrivenDrift) {
  const auto drift = [](double dead_zone_sigmas) {
    MracDrParams p = mrac_dr_params();
    p.mrac.adaptation.gamma1 = 2e-2;
    p.dead_zone_sigmas = dead_zone_sigmas;
    auto law = MracDr::create(p, kPeriod);
    EXPECT_TRUE(law.has_value());
    testing::LtiPlant plant(5015.0, 30.6, kPeriod);
    std::mt19937 rng(5);
    std::normal_distribution<double> noise(0.0, 0.1);
    double previous_deg = 0.0;
    for (int k = 0; k < 6000; ++k) {
      const double position_deg = plant.measure().position_deg + noise(rng);
      const MeasurementDeg measured{position_deg, (position_deg - previous_deg) / kPeriod};
      previous_deg = position_deg;
      plant.advance(law->step(measured, SetpointDeg{}, kPeriod).voltage_v);
    }
    const AdaptiveGains start = initial_gains(p.mrac);
    return std::abs(law->gains().k2_v_s_per_deg - start.k2_v_s_per_deg);
  };

  const double without = drift(0.0);
  const double with = drift(3.0);

  EXPECT_GT(without, 1e-4);
  EXPECT_LT(with, 0.1 * without);
}

}  // namespace
}  // namespace mrac::control
