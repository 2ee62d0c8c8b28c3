#include "mrac/experiment/run_loop.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>

#include "mrac/config/arm_config.hpp"

namespace mrac::experiment {
namespace {

// The idealised arm: these tests check the loop's sampling and quantisation, not the plant.
const std::string kArmFile = std::string(MRAC_SOURCE_DIR) + "/deploy/robots/arm4_ideal.yaml";

sim::ArmModel reference_arm() {
  auto model = config::load_arm_model_file(kArmFile);
  if (!model) {
    std::cerr << model.error().message << '\n';
    std::abort();
  }
  return *model;
}

// A PD law without derivative filter: u = kp·(θd − θ) + kd·(θ̇d − θ̇) shows what it was fed.
constexpr double kKp_v_per_deg = 0.1;
constexpr double kKd_v_s_per_deg = 0.01;

JointLawParams pd_laws() {
  JointLawParams laws;
  for (control::LawParams& joint : laws) {
    joint.pid.gains = {kKp_v_per_deg, 0.0, kKd_v_s_per_deg};
    joint.pid.derivative_filter_time_constant_s = 0.0;
  }
  return laws;
}

RunSpec pd_spec(double duration_s) {
  return {.law = control::LawId::kPid,
          .trajectory = {.amplitude_deg = 30.0, .period_s = 20.0},
          .control_period_s = 0.01,
          .duration_s = duration_s,
          .window_start_s = 0.5,
          .payload = std::nullopt};
}

TEST(CycleSetpoint, HoldsAtCycleZero) {
  const control::SetpointDeg s = cycle_setpoint({30.0, 20.0}, 0, 0.01);

  EXPECT_EQ(s.position_deg, 0.0);
  EXPECT_EQ(s.velocity_deg_s, 0.0);  // the sinusoid's would be 30·2π/20 = 9.42 deg/s
  EXPECT_EQ(s.acceleration_deg_s2, 0.0);
}

TEST(CycleSetpoint, FollowsTheSinusoidFromCycleOne) {
  // q = 30 sin(2π·0.01/20), q' = 30·(π/10) cos(...), q'' = −30·(π/10)² sin(...).
  const control::SetpointDeg first = cycle_setpoint({30.0, 20.0}, 1, 0.01);
  // A quarter period of the fast trajectory: t = 2.5 s, T = 10 s.
  const control::SetpointDeg quarter = cycle_setpoint({30.0, 10.0}, 250, 0.01);

  EXPECT_NEAR(first.position_deg, 0.09424762457638691, 1e-12);
  EXPECT_NEAR(first.velocity_deg_s, 9.424731451392612, 1e-12);
  EXPECT_NEAR(first.acceleration_deg_s2, -0.009301867703113257, 1e-12);
  EXPECT_NEAR(quarter.position_deg, 30.0, 1e-12);
  EXPECT_NEAR(quarter.velocity_deg_s, 0.0, 1e-12);
  EXPECT_NEAR(quarter.acceleration_deg_s2, -11.84352528130723, 1e-9);
}

TEST(QuantisedMeasurement, IsCountsTimesResolutionAndDeltaCountsOverPeriod) {
  const control::MeasurementDeg m = quantised_measurement(1000, 997, 0.0035, 0.01);
  const control::MeasurementDeg back = quantised_measurement(-5, 2, 0.03, 0.001);
  const control::MeasurementDeg still = quantised_measurement(42, 42, 0.0055, 0.01);

  EXPECT_NEAR(m.position_deg, 3.5, 1e-12);
  EXPECT_NEAR(m.velocity_deg_s, 1.05, 1e-12);  // 3 counts · 0.0035° / 10 ms
  EXPECT_NEAR(back.position_deg, -0.15, 1e-12);
  EXPECT_NEAR(back.velocity_deg_s, -210.0, 1e-9);  // −7 counts · 0.03° / 1 ms
  EXPECT_EQ(still.velocity_deg_s, 0.0);
}

TEST(RoundToMillivolts, RoundsToTheNearestWholeMillivolt) {
  EXPECT_DOUBLE_EQ(round_to_millivolts(2.71828), 2.718);
  EXPECT_DOUBLE_EQ(round_to_millivolts(0.0004999), 0.0);
  EXPECT_DOUBLE_EQ(round_to_millivolts(-0.0015001), -0.002);
  EXPECT_DOUBLE_EQ(round_to_millivolts(-4.99951), -5.0);
  EXPECT_DOUBLE_EQ(round_to_millivolts(0.0125), 0.013);  // halves away from zero
}

TEST(Run, RecordsEveryCycleFromZeroToTheEnd) {
  auto result = run(reference_arm(), pd_laws(), pd_spec(1.0));

  ASSERT_TRUE(result.has_value()) << result.error().message;
  ASSERT_EQ(result->cycles.size(), 101U);
  EXPECT_DOUBLE_EQ(result->cycles[37].t_s, 0.37);
  EXPECT_DOUBLE_EQ(result->cycles.back().t_s, 1.0);
}

TEST(Run, CycleZeroSeesTheHoldAtRestAndCommandsNothing) {
  auto result = run(reference_arm(), pd_laws(), pd_spec(0.1));

  ASSERT_TRUE(result.has_value()) << result.error().message;
  const CycleRecord& first = result->cycles.front();
  for (std::size_t j = 0; j < kJointCount; ++j) {
    EXPECT_EQ(first.theta_d_deg[j], 0.0);
    EXPECT_EQ(first.theta_deg[j], 0.0);
    // With the sinusoid's velocity the PD would command kd·9.42 = 0.094 V.
    EXPECT_EQ(first.u_v[j], 0.0);
  }
}

TEST(Run, LawsSeeWholeCountsDeltaCountVelocityAndCommandWholeMillivolts) {
  const sim::ArmModel arm = reference_arm();
  const double period_s = 0.01;
  auto result = run(arm, pd_laws(), pd_spec(2.0));

  ASSERT_TRUE(result.has_value()) << result.error().message;
  const auto& cycles = result->cycles;
  int moving_cycles = 0;
  for (std::size_t n = 1; n < cycles.size(); ++n) {
    const control::SetpointDeg s =
        cycle_setpoint({30.0, 20.0}, static_cast<std::int64_t>(n), period_s);
    for (std::size_t j = 0; j < kJointCount; ++j) {
      const double resolution_deg = arm.joints[j].encoder_resolution_deg;
      const double counts = cycles[n].theta_deg[j] / resolution_deg;
      ASSERT_NEAR(counts, std::round(counts), 1e-6) << "cycle " << n << " joint " << j + 1;
      const double velocity_deg_s =
          (cycles[n].theta_deg[j] - cycles[n - 1].theta_deg[j]) / period_s;
      const double expected_v =
          std::round((kKp_v_per_deg * (s.position_deg - cycles[n].theta_deg[j]) +
                      kKd_v_s_per_deg * (s.velocity_deg_s - velocity_deg_s)) *
                     1000.0) /
          1000.0;
      ASSERT_NEAR(cycles[n].u_v[j], expected_v, 1e-9) << "cycle " << n << " joint " << j + 1;
      ASSERT_NEAR(cycles[n].u_v[j] * 1000.0, std::round(cycles[n].u_v[j] * 1000.0), 1e-9);
      EXPECT_DOUBLE_EQ(cycles[n].e_deg[j], cycles[n].theta_deg[j] - s.position_deg);
      moving_cycles += velocity_deg_s != 0.0 ? 1 : 0;
    }
  }
  EXPECT_GT(moving_cycles, 400);  // the arm follows: the velocity check was not vacuous
}

TEST(Run, PayloadStepActsFromItsCycleOn) {
  const sim::ArmModel arm = reference_arm();
  RunSpec with_payload = pd_spec(3.0);
  with_payload.payload = PayloadStep{.time_s = 1.0, .mass_kg = 0.5};
  auto plain = run(arm, pd_laws(), pd_spec(3.0));
  auto loaded = run(arm, pd_laws(), with_payload);

  ASSERT_TRUE(plain.has_value() && loaded.has_value());
  // The mass is added before the plant advances from t = 1 s: cycle 100 is still unaffected.
  for (std::size_t n = 0; n <= 100; ++n) {
    ASSERT_EQ(plain->cycles[n].theta_deg, loaded->cycles[n].theta_deg) << "cycle " << n;
  }
  double largest_difference_deg = 0.0;
  for (std::size_t n = 101; n < plain->cycles.size(); ++n) {
    largest_difference_deg =
        std::max(largest_difference_deg,
                 std::abs(plain->cycles[n].theta_deg[3] - loaded->cycles[n].theta_deg[3]));
  }
  EXPECT_GT(largest_difference_deg, 0.01);
}

TEST(Run, InvalidSpecOrLawIsAnError) {
  RunSpec spec = pd_spec(1.0);
  spec.control_period_s = 0.0;
  JointLawParams bad_laws = pd_laws();
  bad_laws[2].pid.gains.kp_v_per_deg = -1.0;

  auto bad_spec = run(reference_arm(), pd_laws(), spec);
  auto bad_law = run(reference_arm(), bad_laws, pd_spec(1.0));

  ASSERT_FALSE(bad_spec.has_value());
  EXPECT_NE(bad_spec.error().message.find("control_period_s"), std::string::npos);
  ASSERT_FALSE(bad_law.has_value());
  EXPECT_NE(bad_law.error().message.find("joint 3"), std::string::npos) << bad_law.error().message;
}

TEST(Summarise, RmsOverTheWindowAndTheFullRunAndPeakCommand) {
  std::vector<CycleRecord> cycles(3);
  cycles[0] = {.t_s = 0.0, .e_deg = {1.0, 0.0, 0.0, 0.0}, .u_v = {0.5, 0.0, 0.0, -0.25}};
  cycles[1] = {.t_s = 2.0, .e_deg = {2.0, 0.0, 0.0, 0.0}, .u_v = {-1.5, 0.0, 0.0, 0.0}};
  cycles[2] = {.t_s = 3.0, .e_deg = {-3.0, 0.0, 0.0, 4.0}, .u_v = {0.0, 0.0, 0.0, 0.0}};

  const RunSummary summary = summarise(cycles, 2.0);  // t > 2 s: only the last cycle

  EXPECT_DOUBLE_EQ(summary.rms_deg[0], 3.0);
  EXPECT_DOUBLE_EQ(summary.rms_deg[3], 4.0);
  EXPECT_DOUBLE_EQ(summary.rms_full_deg[0], std::sqrt(14.0 / 3.0));
  EXPECT_DOUBLE_EQ(summary.rms_full_deg[1], 0.0);
  EXPECT_DOUBLE_EQ(summary.max_abs_u_v[0], 1.5);
  EXPECT_DOUBLE_EQ(summary.max_abs_u_v[3], 0.25);
}

}  // namespace
}  // namespace mrac::experiment
