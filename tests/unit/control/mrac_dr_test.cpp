#include "mrac/control/mrac_dr.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <tuple>
#include <vector>

#include "lti_plant.hpp"
#include "mrac/control/disturbance_observer.hpp"
#include "mrac/control/mrac.hpp"

namespace mrac::control {
namespace {

constexpr double kPeriod = 0.01;
constexpr double kGain = 5015.0;  // joint 2's nominal model
constexpr double kDamping = 30.6;
constexpr double kResolution = 0.0035;

MracParams mrac_params() {
  MracParams p;
  p.reference_model = {16.5, 0.9103};
  p.nominal = {kGain, kDamping};
  p.adaptation.gamma1 = 1e-3;  // joint 2 of Table 1
  p.adaptation.gamma2 = 5e-4;
  p.adaptation.p12 = 6e-3;
  p.adaptation.p22 = 8e-4;
  return p;
}

MracDrParams mrac_dr_params() {
  MracDrParams p;
  p.mrac = mrac_params();
  p.mrac.reference_model.hold = InputHold::kFirstOrder;
  p.mrac.adaptation.freeze_on_saturation = true;
  p.disturbance_bandwidth_rad_s = 150.0;
  p.disturbance_limit_v = 3.0;
  p.adaptation_filter_time_constant_s = 0.02;
  return p;
}

TEST(DisturbanceObserver, ConvergesToConstantDisturbanceOnNominalPlant) {
  auto observer = DisturbanceObserver::create({{kGain, kDamping}, 40.0}, kPeriod);
  ASSERT_TRUE(observer.has_value());
  testing::LtiPlant plant(kGain, kDamping, kPeriod);
  const double disturbance_deg_s2 = -750.0;

  for (int k = 0; k < 200; ++k) {
    observer->update(plant.measure().velocity_deg_s, kPeriod);
    const double u = 0.3 * std::sin(2.0 * std::numbers::pi * 1.5 * k * kPeriod);
    observer->record_command(u);
    plant.advance(u, disturbance_deg_s2);
  }

  // The half-sample pairing of velocity and command is exact only without damping.
  EXPECT_NEAR(observer->estimate_deg_s2(), disturbance_deg_s2, 0.005 * 750.0);
}

// On a double integrator (a = a0 = 0) d_raw is exact: the first sample sees half of the step
// (its window starts at the step), every later one all of it.
TEST(DisturbanceObserver, FollowsAStepThroughItsFirstOrderFilter) {
  const double bandwidth = 40.0;
  auto observer = DisturbanceObserver::create({{kGain, 0.0}, bandwidth}, kPeriod);
  ASSERT_TRUE(observer.has_value());
  testing::LtiPlant plant(kGain, 0.0, kPeriod);
  std::vector<double> estimate;

  for (int k = 0; k < 40; ++k) {
    estimate.push_back(observer->update(plant.measure().velocity_deg_s, kPeriod));
    observer->record_command(0.0);
    plant.advance(0.0, 100.0);
  }

  const double alpha = 1.0 - std::exp(-bandwidth * kPeriod);
  EXPECT_DOUBLE_EQ(estimate[0], 0.0);
  EXPECT_NEAR(estimate[1], alpha * 50.0, 1e-9);
  EXPECT_NEAR(estimate[2], estimate[1] + alpha * (100.0 - estimate[1]), 1e-9);
  EXPECT_NEAR(estimate[3], estimate[2] + alpha * (100.0 - estimate[2]), 1e-9);
  EXPECT_NEAR(estimate[39], 100.0, 1e-3);
}

// A joint whose command reaches the motor three periods late (a = a0 = 0, where d_raw is exact):
// paired with the commands that really acted, d̂ converges to d whatever u does; paired with
// the newest ones it also holds K0·(u(k−4) − u(k−1)), the command's own change.
TEST(DisturbanceObserver, PairsTheAccelerationWithTheDelayedCommand) {
  constexpr int kDelayPeriods = 3;
  const double disturbance_deg_s2 = 400.0;
  auto estimate_error = [&](double command_delay_s) {
    auto observer = DisturbanceObserver::create(
        {.nominal = {kGain, 0.0}, .bandwidth_rad_s = 40.0, .command_delay_s = command_delay_s},
        kPeriod);
    EXPECT_TRUE(observer.has_value());
    testing::LtiPlant plant(kGain, 0.0, kPeriod);
    std::vector<double> sent;
    double worst = 0.0;
    for (int k = 0; k < 300; ++k) {
      const double estimate = observer->update(plant.measure().velocity_deg_s, kPeriod);
      if (k >= 200) {
        worst = std::max(worst, std::abs(estimate - disturbance_deg_s2));
      }
      const double u = 0.3 * std::sin(2.0 * std::numbers::pi * 1.5 * k * kPeriod);
      observer->record_command(u);
      sent.push_back(u);
      const auto n = static_cast<long>(sent.size()) - 1 - kDelayPeriods;
      plant.advance(n >= 0 ? sent[static_cast<std::size_t>(n)] : 0.0, disturbance_deg_s2);
    }
    return worst;
  };

  EXPECT_LT(estimate_error(kDelayPeriods * kPeriod), 1e-6 * disturbance_deg_s2);
  EXPECT_GT(estimate_error(0.0), 0.5 * disturbance_deg_s2);  // K0·0.3 V·(phase of 3 periods)
}

TEST(DisturbanceObserver, RefusesADelayBeyondItsHistory) {
  const double too_long_s = (kMaxCommandDelayPeriods + 1) * kPeriod;
  auto observer = DisturbanceObserver::create(
      {.nominal = {kGain, 0.0}, .bandwidth_rad_s = 40.0, .command_delay_s = too_long_s}, kPeriod);
  ASSERT_FALSE(observer.has_value());
  EXPECT_NE(observer.error().message.find("observer_command_delay_s: 0.61 must be at most 60"),
            std::string::npos)
      << observer.error().message;
  auto negative = DisturbanceObserver::create(
      {.nominal = {kGain, 0.0}, .bandwidth_rad_s = 40.0, .command_delay_s = -0.01}, kPeriod);
  ASSERT_FALSE(negative.has_value());
  EXPECT_NE(
      negative.error().message.find("observer_command_delay_s: -0.01 must be finite and >= 0"),
      std::string::npos)
      << negative.error().message;
}

struct TrackingResult {
  double rms_deg;
  double max_abs_u_v;
};

// The paper's fast trajectory on an LTI joint whose true K and a differ from the nominal ones,
// with a disturbance of about 0.2 V, a 0.0035° encoder and Δcounts velocity.
enum class Disturbance { kConstant, kSlowlyVarying };

double disturbance_deg_s2(Disturbance kind, double t_s) {
  return kind == Disturbance::kConstant ? 1200.0
                                        : 900.0 * std::sin(2.0 * std::numbers::pi * 0.2 * t_s);
}

template <class Law>
TrackingResult track(Law law, double gain_factor, double damping_factor, Disturbance kind) {
  testing::LtiPlant plant(kGain * gain_factor, kDamping * damping_factor, kPeriod, kResolution);
  const testing::SineSum trajectory{{{30.0, 0.1}}};
  double sum_squares = 0.0;
  int samples = 0;
  double max_abs_u = 0.0;
  for (int k = 0; k < 4000; ++k) {
    const double t = k * kPeriod;
    const SetpointDeg setpoint = trajectory.at(t);
    if (t > 2.0) {
      const double error = setpoint.position_deg - plant.position_deg();
      sum_squares += error * error;
      ++samples;
    }
    const LawOutput out = law.step(plant.measure(), setpoint, kPeriod);
    plant.advance(out.voltage_v, disturbance_deg_s2(kind, t));
    max_abs_u = std::max(max_abs_u, std::abs(out.voltage_v));
  }
  return {std::sqrt(sum_squares / samples), max_abs_u};
}

class MracDrMismatch : public ::testing::TestWithParam<std::tuple<double, double, Disturbance>> {};

TEST_P(MracDrMismatch, RejectsDisturbanceFarBetterThanMrac) {
  const auto [gain_factor, damping_factor, kind] = GetParam();
  auto mrac = Mrac::create(mrac_params(), kPeriod);
  auto mrac_dr = MracDr::create(mrac_dr_params(), kPeriod);
  ASSERT_TRUE(mrac.has_value() && mrac_dr.has_value());

  const TrackingResult plain = track(*mrac, gain_factor, damping_factor, kind);
  const TrackingResult rejecting = track(*mrac_dr, gain_factor, damping_factor, kind);

  EXPECT_LT(rejecting.rms_deg, 0.05 * plain.rms_deg) << "mrac: " << plain.rms_deg;
  EXPECT_LT(rejecting.rms_deg, 0.1);
  EXPECT_LT(rejecting.max_abs_u_v, 5.0);  // never needed the clamp
}

INSTANTIATE_TEST_SUITE_P(
    NominalModelOffByThirtyPercent, MracDrMismatch,
    ::testing::Combine(::testing::Values(0.7, 1.3), ::testing::Values(0.7, 1.3),
                       ::testing::Values(Disturbance::kConstant, Disturbance::kSlowlyVarying)));

TEST(MracDr, CompensationCancelsAConstantDisturbanceAtRest) {
  auto law = MracDr::create(mrac_dr_params(), kPeriod);
  ASSERT_TRUE(law.has_value());
  testing::LtiPlant plant(kGain, kDamping, kPeriod);
  const double disturbance_deg_s2 = 1200.0;

  for (int k = 0; k < 500; ++k) {
    plant.advance(law->step(plant.measure(), {}, kPeriod).voltage_v, disturbance_deg_s2);
  }

  EXPECT_NEAR(law->diagnostics().disturbance_estimate, -disturbance_deg_s2 / kGain, 1e-4);
  EXPECT_NEAR(plant.position_deg(), 0.0, 1e-3);
}

TEST(MracDr, ObserverCompensationIsClamped) {
  MracDrParams p = mrac_dr_params();
  p.disturbance_limit_v = 0.1;
  auto law = MracDr::create(p, kPeriod);
  ASSERT_TRUE(law.has_value());
  testing::LtiPlant plant(kGain, kDamping, kPeriod);

  for (int k = 0; k < 300; ++k) {
    plant.advance(law->step(plant.measure(), {}, kPeriod).voltage_v, 2000.0);
    EXPECT_LE(std::abs(law->diagnostics().disturbance_estimate), 0.1);
  }
  EXPECT_DOUBLE_EQ(law->diagnostics().disturbance_estimate, -0.1);
}

TEST(MracDr, ResetEmptiesObserverAndRestoresGains) {
  auto law = MracDr::create(mrac_dr_params(), kPeriod);
  auto fresh = MracDr::create(mrac_dr_params(), kPeriod);
  ASSERT_TRUE(law.has_value() && fresh.has_value());
  testing::LtiPlant plant(kGain, kDamping, kPeriod);
  const testing::SineSum trajectory{{{30.0, 0.1}}};
  for (int k = 0; k < 300; ++k) {
    plant.advance(law->step(plant.measure(), trajectory.at(k * kPeriod), kPeriod).voltage_v, 800.0);
  }
  ASSERT_NE(law->diagnostics().disturbance_estimate, 0.0);

  law->reset();

  EXPECT_DOUBLE_EQ(law->gains().k1_v_per_deg, fresh->gains().k1_v_per_deg);
  for (int k = 0; k < 3; ++k) {
    const MeasurementDeg x{1.0 + k, 2.0};
    const SetpointDeg setpoint{2.0, 1.0, 0.0};
    EXPECT_DOUBLE_EQ(law->step(x, setpoint, kPeriod).voltage_v,
                     fresh->step(x, setpoint, kPeriod).voltage_v);
  }
}

// A silent controller (shadowing before a takeover, docs/safety.md) restarted from a stale
// state: the joint's disturbance changed while it was away (1200 -> 1900 deg/s², 0.14 V), and
// another law's commands drive the joint. Its observer must estimate from the applied voltage:
// from its own, unapplied command d̂ never learns the change (d̂ − K0·u_own is all it sees, so any
// offset of u_own stays), and the takeover steps u by that offset.
double takeover_step_v(bool use_applied) {
  auto active = MracDr::create(mrac_dr_params(), kPeriod);
  auto silent = MracDr::create(mrac_dr_params(), kPeriod);
  EXPECT_TRUE(active.has_value() && silent.has_value());
  testing::LtiPlant plant(kGain, kDamping, kPeriod, kResolution);
  const testing::SineSum trajectory{{{30.0, 0.1}}};
  const auto run = [&](int from, int to, double disturbance_deg_s2, bool shadow) {
    double du_v = 0.0;
    for (int k = from; k < to; ++k) {
      const MeasurementDeg x = plant.measure();
      const SetpointDeg setpoint = trajectory.at(k * kPeriod);
      const LawOutput applied = active->step(x, setpoint, kPeriod);
      if (shadow) {
        du_v = std::abs(silent->step(x, setpoint, kPeriod).voltage_v - applied.voltage_v);
      }
      plant.advance(applied.voltage_v, disturbance_deg_s2);
      if (shadow && use_applied) {
        silent->use_applied_voltage(applied.voltage_v);  // what the next JointState reports
      }
    }
    return du_v;
  };
  run(0, 300, 1200.0, false);
  silent->restore(active->adapted_state());  // the state it kept; the link is cut now
  run(300, 600, 1900.0, false);
  return run(600, 700, 1900.0, true);  // the link is back: 1 s silent, then the takeover
}

TEST(MracDr, SilentLawEstimatingFromTheAppliedVoltageTakesOverBumplessly) {
  const double with_applied_v = takeover_step_v(true);
  const double with_own_v = takeover_step_v(false);
  std::printf("takeover |du|: %.4f V from the applied voltage, %.4f V from its own command\n",
              with_applied_v, with_own_v);
  EXPECT_LE(with_applied_v, 0.01);
  EXPECT_GE(with_own_v, 0.1);  // the cause of the multihost 0.18-0.24 V (docs/safety.md)
}

TEST(MracDr, RejectsBadParameters) {
  MracDrParams p = mrac_dr_params();
  p.disturbance_bandwidth_rad_s = 0.0;
  auto law = MracDr::create(p, kPeriod);
  ASSERT_FALSE(law.has_value());
  EXPECT_NE(law.error().message.find("disturbance_bandwidth_rad_s"), std::string::npos);

  p = mrac_dr_params();
  p.adaptation_filter_time_constant_s = -1.0;
  EXPECT_FALSE(MracDr::create(p, kPeriod).has_value());
}

}  // namespace
}  // namespace mrac::control
