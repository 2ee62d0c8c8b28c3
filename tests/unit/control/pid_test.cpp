#include "mrac/control/pid.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mrac::control {
namespace {

TEST(ZieglerNichols, MatchesTheClosedLoopTable) {
  const double ku = 0.92;
  const double tu = 0.16;

  const PidGains gains = ziegler_nichols(ku, tu);

  // Kp = 0.6·Ku, Ti = Tu/2, Td = Tu/8.
  EXPECT_DOUBLE_EQ(gains.kp_v_per_deg, 0.552);
  EXPECT_DOUBLE_EQ(gains.ki_v_per_deg_s, 0.552 / 0.08);
  EXPECT_DOUBLE_EQ(gains.kd_v_s_per_deg, 0.552 * 0.02);
}

PidParams params(double kp, double ki, double kd, double tau_s = 0.0) {
  PidParams p;
  p.gains = {kp, ki, kd};
  p.derivative_filter_time_constant_s = tau_s;
  return p;
}

Pid make(const PidParams& p) {
  auto pid = Pid::create(p, 0.01);
  EXPECT_TRUE(pid.has_value()) << pid.error().message;
  return *pid;
}

TEST(Pid, IsEquation17InParallelForm) {
  Pid pid = make(params(0.5, 2.0, 0.01));

  const LawOutput first = pid.step({1.0, 2.0}, {1.4, 5.0, 0.0}, 0.01);
  const LawOutput second = pid.step({1.1, 2.0}, {1.4, 5.0, 0.0}, 0.01);

  // e = 0.4, ė = 3; the integral holds the errors of previous steps.
  EXPECT_NEAR(first.voltage_v, 0.5 * 0.4 + 0.01 * 3.0, 1e-15);
  EXPECT_NEAR(second.voltage_v, 0.5 * 0.3 + 2.0 * (0.4 * 0.01) + 0.01 * 3.0, 1e-15);
  EXPECT_NEAR(pid.integral_deg_s(), (0.4 + 0.3) * 0.01, 1e-15);
}

TEST(Pid, DerivativeFilterIsFirstOrderLowPass) {
  const double tau = 0.05;
  Pid pid = make(params(0.0, 0.0, 1.0, tau));
  pid.step({0.0, 0.0}, {}, 0.01);  // ė = 0 initialises the filter

  double response = 0.0;
  for (int k = 1; k <= 10; ++k) {
    response = pid.step({0.0, 0.0}, {0.0, 1.0, 0.0}, 0.01).voltage_v;  // ė steps to 1
  }

  EXPECT_NEAR(response, 1.0 - std::exp(-10 * 0.01 / tau), 1e-12);
}

TEST(Pid, OutputIsClampedAndFlagged) {
  Pid pid = make(params(1.0, 0.0, 0.0));

  const LawOutput out = pid.step({0.0, 0.0}, {-20.0, 0.0, 0.0}, 0.01);

  EXPECT_DOUBLE_EQ(out.voltage_v, -5.0);
  EXPECT_TRUE(out.saturated);
}

// Conditional integration: a long saturation does not wind the integral up, so the output
// leaves saturation as soon as the error changes sign.
TEST(Pid, AntiWindupHoldsIntegralWhileSaturated) {
  Pid pid = make(params(0.5, 5.0, 0.0));
  for (int k = 0; k < 500; ++k) {
    ASSERT_TRUE(pid.step({0.0, 0.0}, {20.0, 0.0, 0.0}, 0.01).saturated);
  }
  EXPECT_DOUBLE_EQ(pid.integral_deg_s(), 0.0);  // saturated from the first step

  const LawOutput after = pid.step({20.5, 0.0}, {20.0, 0.0, 0.0}, 0.01);

  EXPECT_FALSE(after.saturated);
  EXPECT_NEAR(after.voltage_v, -0.25, 1e-12);
}

TEST(Pid, IntegratesWhileSaturatedIfTheErrorUnwinds) {
  Pid pid = make(params(0.0, 10.0, 0.0));
  for (int k = 0; k < 300; ++k) {
    pid.step({0.0, 0.0}, {1.0, 0.0, 0.0}, 0.01);  // integrates up to the limit, then holds
  }
  const double wound = pid.integral_deg_s();
  ASSERT_NEAR(wound, 0.5, 0.011);  // Ki·∫e reaches 5 V and stops

  pid.step({2.0, 0.0}, {1.0, 0.0, 0.0}, 0.01);  // still saturated, but e < 0 unwinds

  EXPECT_NEAR(pid.integral_deg_s(), wound - 0.01, 1e-12);
}

TEST(Pid, ResetClearsIntegralAndFilter) {
  Pid pid = make(params(0.5, 2.0, 0.1, 0.05));
  pid.step({0.0, 0.0}, {1.0, 3.0, 0.0}, 0.01);
  pid.step({0.0, 0.0}, {1.0, 3.0, 0.0}, 0.01);

  pid.reset();

  EXPECT_DOUBLE_EQ(pid.integral_deg_s(), 0.0);
  EXPECT_NEAR(pid.step({0.0, 0.0}, {1.0, 3.0, 0.0}, 0.01).voltage_v, 0.5 + 0.1 * 3.0, 1e-15);
}

TEST(Pid, RejectsNegativeGains) {
  auto pid = Pid::create(params(-1.0, 0.0, 0.0), 0.01);
  ASSERT_FALSE(pid.has_value());
  EXPECT_NE(pid.error().message.find("kp_v_per_deg"), std::string::npos);
}

}  // namespace
}  // namespace mrac::control
