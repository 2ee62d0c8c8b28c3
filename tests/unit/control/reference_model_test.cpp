#include "mrac/control/reference_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "lti_plant.hpp"

namespace mrac::control {
namespace {

constexpr double kOmega = 16.5;
constexpr double kDamping = 0.9103;
constexpr double kPeriod = 0.01;

ReferenceModel make(InputHold hold = InputHold::kZeroOrder, double damping = kDamping) {
  auto model = ReferenceModel::create({kOmega, damping, hold}, kPeriod);
  EXPECT_TRUE(model.has_value()) << model.error().message;
  return *model;
}

// Unit-step response of ωn²/(s² + 2ξωn·s + ωn²) for ξ < 1.
double closed_form_step(double t, double wn, double xi) {
  const double wd = wn * std::sqrt(1.0 - xi * xi);
  return 1.0 - std::exp(-xi * wn * t) *
                   (std::cos(wd * t) + xi / std::sqrt(1.0 - xi * xi) * std::sin(wd * t));
}

TEST(ReferenceModel, StepResponseMatchesClosedFormAtEverySample) {
  ReferenceModel model = make();
  model.reset(Eigen::Vector2d::Zero(), 1.0);

  double worst = 0.0;
  for (int k = 1; k <= 200; ++k) {
    const double theta = model.step(1.0)(0);
    worst = std::max(worst, std::abs(theta - closed_form_step(k * kPeriod, kOmega, kDamping)));
  }

  EXPECT_LT(worst, 1e-12);  // the zero-order hold is exact for a constant input
}

TEST(ReferenceModel, LightlyDampedStepResponseMatchesClosedForm) {
  ReferenceModel model = make(InputHold::kZeroOrder, 0.2);
  model.reset(Eigen::Vector2d::Zero(), 30.0);

  double worst = 0.0;
  for (int k = 1; k <= 300; ++k) {
    const double theta = model.step(30.0)(0);
    worst = std::max(worst, std::abs(theta - 30.0 * closed_form_step(k * kPeriod, kOmega, 0.2)));
  }

  EXPECT_LT(worst, 1e-10);
}

TEST(ReferenceModel, DiscreteMatricesMatchHandComputedExponential) {
  const ReferenceModel model = make();
  // Φ = exp(Am·T) from the closed form of a damped oscillator.
  const double wd = kOmega * std::sqrt(1.0 - kDamping * kDamping);
  const double sigma = kDamping * kOmega;
  const double e = std::exp(-sigma * kPeriod);
  const double c = std::cos(wd * kPeriod);
  const double s = std::sin(wd * kPeriod);

  const Eigen::Matrix2d& phi = model.transition();
  EXPECT_NEAR(phi(0, 0), e * (c + sigma / wd * s), 1e-12);
  EXPECT_NEAR(phi(0, 1), e * s / wd, 1e-12);
  EXPECT_NEAR(phi(1, 0), -kOmega * kOmega * e * s / wd, 1e-12);
  EXPECT_NEAR(phi(1, 1), e * (c - sigma / wd * s), 1e-12);
  EXPECT_NEAR(model.input_gain()(0), 1.0 - phi(0, 0), 1e-12);  // unit DC gain
}

TEST(ReferenceModel, InverseModelInputFollowsEquation16) {
  const SetpointDeg setpoint{
      .position_deg = 10.0, .velocity_deg_s = 5.0, .acceleration_deg_s2 = -20.0};

  const double r = inverse_reference_input(setpoint, kOmega, kDamping);

  const double expected =
      (-20.0 + 2.0 * kDamping * kOmega * 5.0 + kOmega * kOmega * 10.0) / (kOmega * kOmega);
  EXPECT_DOUBLE_EQ(r, expected);
}

// With r from eq. (16), the model's output is the trajectory itself. The zero-order hold
// lags it by half a period; the first-order hold removes that lag.
TEST(ReferenceModel, InverseModelReproducesTrajectory) {
  const testing::SineSum trajectory{{{30.0, 0.1}}};  // the paper's fast run: T = 10 s
  double worst_zoh = 0.0;
  double worst_foh = 0.0;
  for (InputHold hold : {InputHold::kZeroOrder, InputHold::kFirstOrder}) {
    ReferenceModel model = make(hold);
    const SetpointDeg start = trajectory.at(0.0);
    model.reset({start.position_deg, start.velocity_deg_s},
                inverse_reference_input(start, kOmega, kDamping));
    double worst = 0.0;
    for (int k = 1; k <= 2000; ++k) {
      const SetpointDeg setpoint = trajectory.at(k * kPeriod);
      const double theta = model.step(inverse_reference_input(setpoint, kOmega, kDamping))(0);
      worst = std::max(worst, std::abs(theta - setpoint.position_deg));
    }
    (hold == InputHold::kZeroOrder ? worst_zoh : worst_foh) = worst;
  }

  const double half_period_lag_deg = 30.0 * 2.0 * std::numbers::pi * 0.1 * kPeriod / 2.0;
  EXPECT_NEAR(worst_zoh, half_period_lag_deg, 0.1 * half_period_lag_deg);
  EXPECT_LT(worst_foh, 0.02 * half_period_lag_deg);
}

// Unit-ramp response: t − 2ξ/ωn + e^(−ξωn·t)·((2ξ/ωn)·cos(ωd·t) + (2ξ² − 1)/ωd·sin(ωd·t)).
double closed_form_ramp(double t, double wn, double xi) {
  const double wd = wn * std::sqrt(1.0 - xi * xi);
  return t - 2.0 * xi / wn +
         std::exp(-xi * wn * t) *
             (2.0 * xi / wn * std::cos(wd * t) + (2.0 * xi * xi - 1.0) / wd * std::sin(wd * t));
}

TEST(ReferenceModel, FirstOrderHoldIsExactForARamp) {
  ReferenceModel foh = make(InputHold::kFirstOrder);
  ReferenceModel zoh = make(InputHold::kZeroOrder);
  foh.reset(Eigen::Vector2d::Zero(), 0.0);
  zoh.reset(Eigen::Vector2d::Zero(), 0.0);

  double worst_foh = 0.0;
  double worst_zoh = 0.0;
  for (int k = 1; k <= 100; ++k) {
    const double t = k * kPeriod;
    const double expected = closed_form_ramp(t, kOmega, kDamping);
    worst_foh = std::max(worst_foh, std::abs(foh.step(t)(0) - expected));
    worst_zoh = std::max(worst_zoh, std::abs(zoh.step(t)(0) - expected));
  }

  EXPECT_LT(worst_foh, 1e-12);
  EXPECT_GT(worst_zoh, 0.4 * kPeriod);  // the zero-order hold lags by about T/2
}

TEST(ReferenceModel, RejectsBadParameters) {
  EXPECT_FALSE(ReferenceModel::create({0.0, kDamping}, kPeriod).has_value());
  EXPECT_FALSE(ReferenceModel::create({kOmega, -1.0}, kPeriod).has_value());
  auto bad_period = ReferenceModel::create({kOmega, kDamping}, 0.0);
  ASSERT_FALSE(bad_period.has_value());
  EXPECT_NE(bad_period.error().message.find("period_s"), std::string::npos);
}

}  // namespace
}  // namespace mrac::control
