// The loop guard (libs/control/loop_guard.hpp): off it passes the adaptive command through;
// on, it keeps the adaptive law while |θm − θ| stays inside the band, and once the error has
// left it ramps linearly to the fallback PID over blend_s and stays there until reset(). The
// numbers are checked by hand: T = 10 ms, blend 50 ms, so the weight steps by 0.2 per cycle.
// Last, mrac_dr with the guard on an LTI joint: tripped by a disturbance its loop cannot hold,
// it applies the fallback's command and its gains stop adapting.
#include "mrac/control/loop_guard.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "lti_plant.hpp"
#include "mrac/control/mrac_dr.hpp"

namespace mrac::control {
namespace {

constexpr double kPeriod = 0.01;

LoopGuardParams guard_params() {
  LoopGuardParams p;
  p.trip_error_deg = 1.0;
  p.blend_s = 0.05;
  p.fallback.gains = {.kp_v_per_deg = 0.5, .ki_v_per_deg_s = 0.0, .kd_v_s_per_deg = 0.0};
  return p;
}

// θd = 2°, θ = 0°: the fallback PID (kp = 0.5 V/deg) asks for 1 V.
constexpr SetpointDeg kSetpoint{.position_deg = 2.0};
constexpr MeasurementDeg kMeasurement{};

TEST(LoopGuard, OffPassesTheAdaptiveCommandThrough) {
  LoopGuardParams params = guard_params();
  params.trip_error_deg = 0.0;
  auto guard = LoopGuard::create(params, kPeriod);
  ASSERT_TRUE(guard.has_value()) << guard.error().message;

  const double u = guard->step(kMeasurement, kSetpoint, 50.0, -0.3, kPeriod);

  EXPECT_EQ(u, -0.3);
  EXPECT_EQ(guard->fallback_weight(), 0.0);
  EXPECT_FALSE(guard->tripped());
}

TEST(LoopGuard, InsideTheBandTheAdaptiveLawActsAlone) {
  auto guard = LoopGuard::create(guard_params(), kPeriod);
  ASSERT_TRUE(guard.has_value());

  for (int k = 0; k < 100; ++k) {
    // θd − θ is 2° (the fallback would act), but the law tracks its own reference model.
    EXPECT_EQ(guard->step(kMeasurement, kSetpoint, 0.99, -0.3, kPeriod), -0.3);
  }
  EXPECT_FALSE(guard->tripped());
}

TEST(LoopGuard, OutsideTheBandItRampsToTheFallbackAndStays) {
  auto guard = LoopGuard::create(guard_params(), kPeriod);
  ASSERT_TRUE(guard.has_value());

  // Trip: 0.8·(−0.3) + 0.2·1.0 = −0.04 V, then −0.3 → 1 V in steps of 0.2.
  EXPECT_NEAR(guard->step(kMeasurement, kSetpoint, -1.5, -0.3, kPeriod), -0.04, 1e-12);
  EXPECT_TRUE(guard->tripped());
  EXPECT_NEAR(guard->fallback_weight(), 0.2, 1e-12);
  EXPECT_NEAR(guard->step(kMeasurement, kSetpoint, 0.0, -0.3, kPeriod), 0.22, 1e-12);
  for (int k = 0; k < 3; ++k) {
    guard->step(kMeasurement, kSetpoint, 0.0, -0.3, kPeriod);
  }
  // Back inside the band, the fallback stays: 1 V.
  EXPECT_NEAR(guard->step(kMeasurement, kSetpoint, 0.0, -0.3, kPeriod), 1.0, 1e-12);
  EXPECT_EQ(guard->fallback_weight(), 1.0);

  guard->reset();

  EXPECT_EQ(guard->step(kMeasurement, kSetpoint, 0.0, -0.3, kPeriod), -0.3);
  EXPECT_FALSE(guard->tripped());
}

// Level 1°, budget 0.02 deg·s: 0.5° of excess adds 0.005 deg·s a cycle, so a lasting excess
// trips on the fifth cycle (0.025 > 0.02); three such cycles, drained again by 0.5° below the
// level (−0.005 a cycle), do not.
TEST(LoopGuard, ABudgetLetsAShortExcessPassAndTripsOnALastingOne) {
  LoopGuardParams params = guard_params();
  params.trip_budget_deg_s = 0.02;
  auto guard = LoopGuard::create(params, kPeriod);
  ASSERT_TRUE(guard.has_value()) << guard.error().message;

  for (int k = 0; k < 3; ++k) {
    guard->step(kMeasurement, kSetpoint, 1.5, -0.3, kPeriod);
  }
  EXPECT_NEAR(guard->excess_deg_s(), 0.015, 1e-12);
  for (int k = 0; k < 5; ++k) {
    guard->step(kMeasurement, kSetpoint, -0.5, -0.3, kPeriod);
  }
  EXPECT_EQ(guard->excess_deg_s(), 0.0);
  EXPECT_FALSE(guard->tripped());
  for (int k = 0; k < 4; ++k) {
    guard->step(kMeasurement, kSetpoint, -1.5, -0.3, kPeriod);
  }
  EXPECT_FALSE(guard->tripped());
  guard->step(kMeasurement, kSetpoint, -1.5, -0.3, kPeriod);
  EXPECT_TRUE(guard->tripped());
}

TEST(LoopGuard, ANonFiniteErrorTrips) {
  auto guard = LoopGuard::create(guard_params(), kPeriod);
  ASSERT_TRUE(guard.has_value());

  guard->step(kMeasurement, kSetpoint, std::nan(""), -0.3, kPeriod);

  EXPECT_TRUE(guard->tripped());
}

TEST(LoopGuard, BadParametersNameTheKey) {
  LoopGuardParams negative = guard_params();
  negative.trip_error_deg = -1.0;
  LoopGuardParams no_ramp = guard_params();
  no_ramp.blend_s = 0.0;
  LoopGuardParams negative_budget = guard_params();
  negative_budget.trip_budget_deg_s = -0.1;

  auto a = LoopGuard::create(negative, kPeriod);
  auto b = LoopGuard::create(no_ramp, kPeriod);
  auto c = LoopGuard::create(negative_budget, kPeriod);

  ASSERT_FALSE(a.has_value());
  EXPECT_NE(a.error().message.find("loop_guard_error_deg"), std::string::npos) << a.error().message;
  ASSERT_FALSE(b.has_value());
  EXPECT_NE(b.error().message.find("loop_guard_blend_s"), std::string::npos) << b.error().message;
  ASSERT_FALSE(c.has_value());
  EXPECT_NE(c.error().message.find("loop_guard_budget_deg_s"), std::string::npos)
      << c.error().message;
}

// Joint 2's nominal model of the LTI tests, held at 0° against a 20000 deg/s² disturbance that
// the ±3 V compensation cannot cancel (K0·3 V = 15045 deg/s²): the joint sags, the guard trips,
// and from then on the law applies the fallback's 0.5 V/deg·(0 − θ) and its gains stay.
TEST(LoopGuard, MracDrHandsAJointItCannotHoldToTheFallback) {
  constexpr double kGain = 5015.0;
  constexpr double kDamping = 30.6;
  MracDrParams params;
  params.mrac.reference_model = {16.5, 0.9103};
  params.mrac.nominal = {kGain, kDamping};
  params.mrac.adaptation.gamma1 = 1e-3;
  params.mrac.adaptation.gamma2 = 5e-4;
  params.mrac.adaptation.p12 = 6e-3;
  params.mrac.adaptation.p22 = 8e-4;
  params.disturbance_bandwidth_rad_s = 150.0;
  params.disturbance_limit_v = 3.0;
  params.loop_guard = guard_params();
  auto law = MracDr::create(params, kPeriod);
  ASSERT_TRUE(law.has_value()) << law.error().message;
  testing::LtiPlant plant(kGain, kDamping, kPeriod);

  int tripped_at = -1;
  AdaptiveGains at_full_weight{};
  double last_u = 0.0;
  MeasurementDeg last{};
  for (int k = 0; k < 300; ++k) {
    last = plant.measure();
    last_u = law->step(last, SetpointDeg{}, kPeriod).voltage_v;
    if (tripped_at < 0 && law->loop_guard().tripped()) {
      tripped_at = k;
    }
    if (tripped_at >= 0 && k == tripped_at + 5) {
      at_full_weight = law->gains();
    }
    plant.advance(last_u, -20000.0);
  }

  ASSERT_GE(tripped_at, 0);
  EXPECT_EQ(law->loop_guard().fallback_weight(), 1.0);
  EXPECT_NEAR(last_u, std::clamp(-0.5 * last.position_deg, -5.0, 5.0), 1e-12);
  EXPECT_EQ(law->gains().k1_v_per_deg, at_full_weight.k1_v_per_deg);
  EXPECT_EQ(law->gains().phi_v_per_deg, at_full_weight.phi_v_per_deg);
}

}  // namespace
}  // namespace mrac::control
