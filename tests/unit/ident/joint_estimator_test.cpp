#include "mrac/ident/joint_estimator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace mrac::ident {
namespace {

constexpr double kPeriod_s = 0.01;

struct Plant {
  double gain_deg_s2_per_v;
  double damping_per_s;
  double stiffness_per_s2;
  double dead_time_s;
  double drive_lag_s = 0.0;  ///< first-order lag of the drive, T_d·v̇ = u(t − τ) − v
};

struct Record {
  std::vector<double> position_deg;
  std::vector<double> voltage_v;
};

/// θ̈ = −a·θ̇ + g_s·θ + K·u(t − τ) integrated with 200 Euler steps per period, excited by a
/// random ±0.1 V binary signal with a weak pull back to 0; `noise_deg` (1 σ) on the samples.
Record simulate(const Plant& plant, double noise_deg, int samples) {
  constexpr int kSubsteps = 200;
  const double h = kPeriod_s / kSubsteps;
  const auto delay_steps = static_cast<std::size_t>(std::lround(plant.dead_time_s / h));
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<double> applied;  // the command at every substep
  Record r;
  double x = 0.0, v = 0.0, drive = 0.0, level = 0.1;
  for (int n = 0; n < samples; ++n) {
    const double measured = x + noise_deg * noise(rng);
    if (rng() % 3 == 0) {
      level = -level;
    }
    const double u = level - 0.02 * measured;
    r.position_deg.push_back(measured);
    r.voltage_v.push_back(u);
    for (int k = 0; k < kSubsteps; ++k) {
      applied.push_back(u);
      const double delayed =
          applied.size() > delay_steps ? applied[applied.size() - 1 - delay_steps] : 0.0;
      drive = plant.drive_lag_s > 0.0 ? drive + h * (delayed - drive) / plant.drive_lag_s : delayed;
      v += h * (-plant.damping_per_s * v + plant.stiffness_per_s2 * x +
                plant.gain_deg_s2_per_v * drive);
      x += h * v;
    }
  }
  return r;
}

TEST(JointEstimatorTest, RecoversALinearPlantWithAFractionalDeadTime) {
  const Plant plant{9775.0, 98.9, 30.9, 0.0123};
  const Record r = simulate(plant, 0.0, 2000);
  auto m = estimate_joint_model(r.position_deg, r.voltage_v, {}, EstimatorParams{});
  ASSERT_TRUE(m.has_value()) << m.error().message;
  // The Euler integration of the truth is the only model error: well under 1%.
  EXPECT_NEAR(m->gain_deg_s2_per_v.value / plant.gain_deg_s2_per_v, 1.0, 0.01);
  EXPECT_NEAR(m->damping_per_s.value / plant.damping_per_s, 1.0, 0.01);
  EXPECT_NEAR(m->gravity_stiffness_per_s2.value, plant.stiffness_per_s2, 0.5);
  EXPECT_NEAR(m->dead_time_s.value, plant.dead_time_s, 0.001);
  EXPECT_NEAR(m->coulomb_v.value, 0.0, 1e-3);
}

// Joint 3 of arm4.yaml in miniature: a 15 ms drive lag beside a 10 ms mechanical pole. Told
// the lag, the fit divides its pole out and finds the mechanics; not told, the rigid model
// takes the slower pole for a (K and a both about 35% low, as docs/commissioning.md measured).
TEST(JointEstimatorTest, ADriveLagFromTheDatasheetIsDividedOut) {
  const Plant plant{9775.0, 98.9, 30.9, 0.0123, 0.015};
  const Record r = simulate(plant, 0.0, 2000);
  EstimatorParams told;
  told.drive_lag_s = plant.drive_lag_s;
  auto m = estimate_joint_model(r.position_deg, r.voltage_v, {}, told);
  ASSERT_TRUE(m.has_value()) << m.error().message;
  EXPECT_NEAR(m->gain_deg_s2_per_v.value / plant.gain_deg_s2_per_v, 1.0, 0.02);
  EXPECT_NEAR(m->damping_per_s.value / plant.damping_per_s, 1.0, 0.02);
  EXPECT_NEAR(m->gravity_stiffness_per_s2.value, plant.stiffness_per_s2, 1.0);
  EXPECT_NEAR(m->dead_time_s.value, plant.dead_time_s, 0.002);

  auto rigid = estimate_joint_model(r.position_deg, r.voltage_v, {}, EstimatorParams{});
  ASSERT_TRUE(rigid.has_value()) << rigid.error().message;
  EXPECT_LT(rigid->damping_per_s.value / plant.damping_per_s, 0.85);

  EstimatorParams bad;
  bad.drive_lag_s = -0.01;
  auto refused = estimate_joint_model(r.position_deg, r.voltage_v, {}, bad);
  ASSERT_FALSE(refused.has_value());
  EXPECT_NE(refused.error().message.find("drive_lag_s"), std::string::npos);
}

TEST(JointEstimatorTest, WithPositionNoiseAndMultipleShootingStaysClose) {
  const Plant plant{2386.0, 84.0, 0.0, 0.024};
  const Record r = simulate(plant, 0.01, 3000);
  EstimatorParams params;
  params.estimate_initial_positions = true;
  auto m = estimate_joint_model(r.position_deg, r.voltage_v, {}, params);
  ASSERT_TRUE(m.has_value()) << m.error().message;
  EXPECT_NEAR(m->gain_deg_s2_per_v.value / plant.gain_deg_s2_per_v, 1.0, 0.1);
  EXPECT_NEAR(m->damping_per_s.value / plant.damping_per_s, 1.0, 0.1);
  EXPECT_GT(m->gain_deg_s2_per_v.standard_error, 0.0);
  EXPECT_LT(std::abs(m->gain_deg_s2_per_v.value - plant.gain_deg_s2_per_v),
            5.0 * m->gain_deg_s2_per_v.standard_error + 0.02 * plant.gain_deg_s2_per_v);
}

TEST(JointEstimatorTest, RefusesTooFewSamplesAndMismatchedRecords) {
  const Record r = simulate({5000.0, 40.0, 0.0, 0.0}, 0.0, 30);
  EXPECT_FALSE(estimate_joint_model(r.position_deg, r.voltage_v, {}, EstimatorParams{}));
  std::vector<double> shorter(r.voltage_v.begin(), r.voltage_v.end() - 1);
  auto m = estimate_joint_model(r.position_deg, shorter, {}, EstimatorParams{});
  ASSERT_FALSE(m.has_value());
  EXPECT_NE(m.error().message.find("differ in length"), std::string::npos);
  EstimatorParams bad;
  bad.period_s = 0.0;
  m = estimate_joint_model(r.position_deg, r.voltage_v, {}, bad);
  ASSERT_FALSE(m.has_value());
  EXPECT_NE(m.error().message.find("period_s"), std::string::npos);
}

TEST(JointEstimatorTest, BatchStandardErrorIsTheSpreadOverRootN) {
  // mean 2.5, Σ(x − mean)² = 5, sample variance 5/3, over n = 4: √(5/12).
  const std::vector<double> values{1.0, 2.0, 3.0, 4.0};
  EXPECT_NEAR(batch_standard_error(values), std::sqrt(5.0 / 12.0), 1e-12);
  EXPECT_EQ(batch_standard_error(std::vector<double>{3.0}), 0.0);
  EXPECT_EQ(batch_standard_error({}), 0.0);
}

TEST(JointEstimatorTest, SegmentStandardErrorsAreAFloorUnderTheCriterionsOwn) {
  const Plant plant{2386.0, 84.0, 0.0, 0.024};
  const Record r = simulate(plant, 0.01, 3000);
  EstimatorParams criterion_only;
  criterion_only.stderr_segments = 0;
  criterion_only.max_relative_stderr = 0.0;
  auto plain = estimate_joint_model(r.position_deg, r.voltage_v, {}, criterion_only);
  ASSERT_TRUE(plain.has_value()) << plain.error().message;
  EXPECT_EQ(plain->gain_segment_stderr_deg_s2_per_v, 0.0);

  auto m = estimate_joint_model(r.position_deg, r.voltage_v, {}, EstimatorParams{});
  ASSERT_TRUE(m.has_value()) << m.error().message;
  // The same fit; only the errors change.
  EXPECT_EQ(m->gain_deg_s2_per_v.value, plain->gain_deg_s2_per_v.value);
  EXPECT_GT(m->gain_segment_stderr_deg_s2_per_v, 0.0);
  EXPECT_GT(m->damping_segment_stderr_per_s, 0.0);
  EXPECT_EQ(m->gain_deg_s2_per_v.standard_error,
            std::max(plain->gain_deg_s2_per_v.standard_error, m->gain_segment_stderr_deg_s2_per_v));
  EXPECT_EQ(m->damping_per_s.standard_error,
            std::max(plain->damping_per_s.standard_error, m->damping_segment_stderr_per_s));
}

TEST(JointEstimatorTest, RefusesAFitThatIsNotReproducibleAndSaysWhy) {
  const Plant plant{2386.0, 84.0, 0.0, 0.024};
  const Record r = simulate(plant, 0.01, 3000);
  EstimatorParams strict;
  strict.max_relative_stderr = 1e-6;  // no real fit is this reproducible
  auto m = estimate_joint_model(r.position_deg, r.voltage_v, {}, strict);
  ASSERT_FALSE(m.has_value());
  EXPECT_NE(m.error().message.find("not reproducible"), std::string::npos) << m.error().message;
  EXPECT_NE(m.error().message.find("K = "), std::string::npos) << m.error().message;

  EstimatorParams bad;
  bad.stderr_segments = -1;
  m = estimate_joint_model(r.position_deg, r.voltage_v, {}, bad);
  ASSERT_FALSE(m.has_value());
  EXPECT_NE(m.error().message.find("stderr_segments"), std::string::npos);
}

}  // namespace
}  // namespace mrac::ident
