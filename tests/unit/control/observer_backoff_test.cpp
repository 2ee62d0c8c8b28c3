#include "mrac/control/observer_backoff.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "mrac/control/mrac_dr.hpp"

namespace mrac::control {
namespace {

constexpr double kPeriod = 0.01;
constexpr double kBandwidth = 150.0;
constexpr double kFloor = 10.0;

ObserverBackoff make_backoff() {
  auto backoff = ObserverBackoff::create(
      {.bandwidth_rad_s = kBandwidth, .min_bandwidth_rad_s = kFloor, .limit_v = 0.05}, kPeriod);
  EXPECT_TRUE(backoff.has_value());
  return *backoff;
}

double sine(double amplitude_v, double frequency_rad_s, int cycle) {
  return amplitude_v * std::sin(frequency_rad_s * cycle * kPeriod);
}

TEST(ObserverBackoff, SlowCompensationKeepsTheBandwidth) {
  // A gravity swing along the fast trajectory, 0.3 V at 2π/10 s, plus a constant offset: the
  // two high-pass stages pass about 4% of it, so ωf stays above 90% in steady state.
  ObserverBackoff backoff = make_backoff();
  double lowest = kBandwidth;
  for (int k = 0; k < 8000; ++k) {
    const double bandwidth = backoff.update(0.3 + sine(0.3, 2.0 * std::numbers::pi / 10.0, k));
    if (k >= 5000) {  // after the start's transient has decayed (10 s release)
      lowest = std::min(lowest, bandwidth);
    }
  }
  EXPECT_GT(lowest, 0.9 * kBandwidth);
}

TEST(ObserverBackoff, OscillationLowersItAndItRecoversAfterwards) {
  ObserverBackoff backoff = make_backoff();
  // A 2 Hz oscillation of 0.5 V, as after the payload step on arm4.yaml's joint 4.
  for (int k = 0; k < 200; ++k) {
    backoff.update(sine(0.5, 12.5, k));
  }
  EXPECT_LT(backoff.bandwidth_rad_s(), kFloor + 0.05 * (kBandwidth - kFloor));
  EXPECT_GT(backoff.oscillation_v(), 0.2);
  // Quiet again: P decays with the 10 s release; 90 s bring ωf back.
  for (int k = 0; k < 9000; ++k) {
    backoff.update(0.0);
  }
  EXPECT_GT(backoff.bandwidth_rad_s(), 0.9 * kBandwidth);
  backoff.reset();
  EXPECT_DOUBLE_EQ(backoff.bandwidth_rad_s(), kBandwidth);
}

TEST(ObserverBackoff, RejectsAFloorAboveTheBandwidth) {
  EXPECT_FALSE(ObserverBackoff::create(
                   {.bandwidth_rad_s = 50.0, .min_bandwidth_rad_s = 60.0, .limit_v = 0.05}, kPeriod)
                   .has_value());
  EXPECT_FALSE(ObserverBackoff::create(
                   {.bandwidth_rad_s = 50.0, .min_bandwidth_rad_s = 10.0, .limit_v = 0.0}, kPeriod)
                   .has_value());
}

TEST(ObserverBackoff, MracDrRejectsABadFloorOnlyWhenTheBackoffIsOn) {
  MracDrParams p;
  p.mrac.reference_model = {16.5, 0.9103};
  p.mrac.nominal = {5015.0, 30.6};
  p.mrac.adaptation.p12 = 6e-3;
  p.mrac.adaptation.p22 = 8e-4;
  p.disturbance_bandwidth_rad_s = 150.0;
  p.disturbance_limit_v = 3.0;
  p.observer_min_bandwidth_rad_s = 200.0;
  EXPECT_TRUE(MracDr::create(p, kPeriod).has_value());
  p.observer_backoff_limit_v = 0.05;
  EXPECT_FALSE(MracDr::create(p, kPeriod).has_value());
  p.observer_min_bandwidth_rad_s = 10.0;
  auto law = MracDr::create(p, kPeriod);
  ASSERT_TRUE(law.has_value());
  EXPECT_DOUBLE_EQ(law->observer_bandwidth_rad_s(), 150.0);
}

}  // namespace
}  // namespace mrac::control
