// What happens first in a diverging run (services/experiment/montecarlo_onset.cpp), on
// synthetic records: a growing 3 Hz oscillation, a saturation before the error grows, a slow
// drift, and a run that never diverges.
#include "montecarlo_onset.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

namespace mrac::experiment {
namespace {

constexpr double kPeriodS = 0.01;

std::vector<CycleRecord> record(const std::function<double(double)>& error_deg,
                                const std::function<double(double)>& command_v) {
  std::vector<CycleRecord> cycles(4001);
  for (std::size_t n = 0; n < cycles.size(); ++n) {
    const double t = static_cast<double>(n) * kPeriodS;
    cycles[n].t_s = t;
    cycles[n].e_deg[2] = error_deg(t);
    cycles[n].u_v[2] = command_v(t);
  }
  return cycles;
}

TEST(MonteCarloOnset, AGrowingOscillationIsFoundWithItsFrequency) {
  // 0.05°·e^(0.4 t)·sin(2π·3 t): |e| passes 10° near t = 13 s; u stays at 1 V.
  const auto cycles = record(
      [](double t) {
        return 0.05 * std::exp(0.4 * t) * std::sin(2.0 * std::numbers::pi * 3.0 * t);
      },
      [](double) { return 1.0; });

  const DivergenceOnset onset = divergence_onset(cycles, 2, 10.0, 5.0);

  EXPECT_EQ(onset.cause, OnsetCause::kOscillation);
  EXPECT_NEAR(onset.oscillation_hz, 3.0, 0.3);
  EXPECT_NEAR(onset.oscillation_growth, std::exp(0.4), 0.1);
  EXPECT_NEAR(onset.diverged_at_s, std::log(10.0 / 0.05) / 0.4, 0.2);
  EXPECT_TRUE(std::isnan(onset.saturated_at_s));
}

TEST(MonteCarloOnset, ASaturationBeforeTheErrorGrowsIsASaturation) {
  // u at −5 V from t = 10 s, e then growing as 3·(t − 10)²: |e| > 10° at t = 11.83 s.
  const auto cycles =
      record([](double t) { return t < 10.0 ? 0.0 : 3.0 * (t - 10.0) * (t - 10.0); },
             [](double t) { return t < 10.0 ? 0.5 : -5.0; });

  const DivergenceOnset onset = divergence_onset(cycles, 2, 10.0, 5.0);

  EXPECT_EQ(onset.cause, OnsetCause::kSaturation);
  EXPECT_NEAR(onset.saturated_at_s, 10.0, 1e-9);
  EXPECT_NEAR(onset.diverged_at_s, 10.0 + std::sqrt(10.0 / 3.0), 0.011);
  EXPECT_NEAR(onset.saturated_s, std::sqrt(10.0 / 3.0), 0.02);
}

TEST(MonteCarloOnset, ASlowDriftIsNeither) {
  const auto cycles = record([](double t) { return 0.5 * t; }, [](double) { return 2.0; });

  const DivergenceOnset onset = divergence_onset(cycles, 2, 10.0, 5.0);

  EXPECT_EQ(onset.cause, OnsetCause::kDrift);
  EXPECT_NEAR(onset.diverged_at_s, 20.01, 0.011);
}

TEST(MonteCarloOnset, ARunThatHoldsHasNoOnset) {
  const auto cycles =
      record([](double t) { return 0.5 * std::sin(t); }, [](double) { return 5.0; });

  const DivergenceOnset onset = divergence_onset(cycles, 2, 10.0, 5.0);

  EXPECT_EQ(onset.cause, OnsetCause::kNone);
  EXPECT_TRUE(std::isnan(onset.diverged_at_s));
  EXPECT_EQ(onset.saturated_s, 0.0);
}

}  // namespace
}  // namespace mrac::experiment
