// The warm-start side of JointLaw: the adapted state out and back in, and its checks.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "law_params.hpp"
#include "lti_plant.hpp"
#include "mrac/control/joint_law.hpp"

namespace mrac::control {
namespace {

constexpr double kPeriod_s = 0.01;

// A poor start (0.3× the nominal gains), so that what the adaptation learned matters.
LawParams poor_start() {
  LawParams p = testing::joint2_params();
  p.mrac.adaptation.initial_gain_scale = 0.3;
  p.mrac_dr.mrac.adaptation.initial_gain_scale = 0.3;
  return p;
}

// RMS tracking error [deg] of `law` over `cycles` on joint 2's LTI model with a gravity-like
// disturbance, from rest, on a 30 deg 0.2 Hz sine.
double run_rms_deg(JointLaw& law, int cycles) {
  testing::LtiPlant plant(5015.0, 30.6, kPeriod_s, 0.0035);
  const testing::SineSum trajectory{{{30.0, 0.2}}};
  double sum = 0.0;
  for (int k = 0; k < cycles; ++k) {
    const MeasurementDeg x = plant.measure();
    const SetpointDeg target = trajectory.at(k * kPeriod_s);
    const double e = target.position_deg - x.position_deg;
    sum += e * e;
    plant.advance(law.step(x, target, kPeriod_s).voltage_v, 300.0);
  }
  return std::sqrt(sum / cycles);
}

TEST(AdaptedState, PidAndTdeNtsmHaveNone) {
  for (LawId id : {LawId::kPid, LawId::kTdeNtsm}) {
    auto law = JointLaw::create(id, testing::joint2_params(), kPeriod_s);
    ASSERT_TRUE(law.has_value());
    EXPECT_FALSE(law->adapted_state().has_value());
    EXPECT_FALSE(law->restore(AdaptedState{}));
    const auto ok = law->check_adapted_state(AdaptedState{});
    ASSERT_FALSE(ok.has_value());
    EXPECT_NE(ok.error().message.find("has no adapted state"), std::string::npos);
  }
}

TEST(AdaptedState, RestoreGivesBackTheGainsAndTheObserverEstimate) {
  for (LawId id : {LawId::kMrac, LawId::kMracDr}) {
    auto learned = JointLaw::create(id, poor_start(), kPeriod_s);
    auto fresh = JointLaw::create(id, poor_start(), kPeriod_s);
    ASSERT_TRUE(learned.has_value() && fresh.has_value());
    run_rms_deg(*learned, 3000);
    const AdaptedState state = *learned->adapted_state();
    EXPECT_NE(state.gains.k1_v_per_deg, fresh->adapted_state()->gains.k1_v_per_deg)
        << law_name(id) << ": nothing was learned";
    ASSERT_TRUE(fresh->check_adapted_state(state).has_value()) << law_name(id);
    ASSERT_TRUE(fresh->restore(state));
    const AdaptedState restored = *fresh->adapted_state();
    EXPECT_EQ(restored.gains.k1_v_per_deg, state.gains.k1_v_per_deg);
    EXPECT_EQ(restored.gains.k2_v_s_per_deg, state.gains.k2_v_s_per_deg);
    EXPECT_EQ(restored.gains.phi_v_per_deg, state.gains.phi_v_per_deg);
    EXPECT_EQ(restored.disturbance_estimate_deg_s2, state.disturbance_estimate_deg_s2);
    if (id == LawId::kMracDr) {
      EXPECT_NE(state.disturbance_estimate_deg_s2, 0.0);
    }
  }
}

// The point of a warm start: the first 2 s after a restart track better than a cold start.
// mrac_dr by more than half (measured 0.17×); the paper's mrac less (0.71×), as its gains cannot
// absorb the constant disturbance, which dominates its error either way.
TEST(AdaptedState, AWarmStartTracksTheFirstTwoSecondsBetter) {
  for (LawId id : {LawId::kMrac, LawId::kMracDr}) {
    auto learned = JointLaw::create(id, poor_start(), kPeriod_s);
    ASSERT_TRUE(learned.has_value());
    run_rms_deg(*learned, 6000);
    auto cold = JointLaw::create(id, poor_start(), kPeriod_s);
    auto warm = JointLaw::create(id, poor_start(), kPeriod_s);
    ASSERT_TRUE(cold.has_value() && warm.has_value());
    ASSERT_TRUE(warm->restore(*learned->adapted_state()));
    const double cold_rms = run_rms_deg(*cold, 200);
    const double warm_rms = run_rms_deg(*warm, 200);
    std::printf("%s: first 2 s RMS cold %.4f deg, warm %.4f deg (ratio %.3f)\n",
                std::string(law_name(id)).c_str(), cold_rms, warm_rms, warm_rms / cold_rms);
    EXPECT_LE(warm_rms, (id == LawId::kMracDr ? 0.5 : 0.8) * cold_rms) << law_name(id);
  }
}

TEST(AdaptedState, ChecksNameTheBadField) {
  auto law = JointLaw::create(LawId::kMracDr, testing::joint2_params(), kPeriod_s);
  ASSERT_TRUE(law.has_value());
  const AdaptedState good = *law->adapted_state();
  ASSERT_TRUE(law->check_adapted_state(good).has_value());

  AdaptedState nan = good;
  nan.gains.k2_v_s_per_deg = std::numeric_limits<double>::quiet_NaN();
  auto ok = law->check_adapted_state(nan);
  ASSERT_FALSE(ok.has_value());
  EXPECT_NE(ok.error().message.find("k2_v_s_per_deg"), std::string::npos) << ok.error().message;
  EXPECT_FALSE(law->restore(nan));

  AdaptedState outside = good;
  outside.gains.k1_v_per_deg = -0.5;  // the box is [-0.2, -0.01]
  ok = law->check_adapted_state(outside);
  ASSERT_FALSE(ok.has_value());
  EXPECT_NE(ok.error().message.find("k1_v_per_deg: -0.5 lies outside [-0.2, -0.01]"),
            std::string::npos)
      << ok.error().message;

  AdaptedState other_model = good;
  other_model.model.gain_deg_s2_per_v = 4000.0;
  ok = law->check_adapted_state(other_model);
  ASSERT_FALSE(ok.has_value());
  EXPECT_NE(ok.error().message.find("model.gain_deg_s2_per_v: 4000"), std::string::npos)
      << ok.error().message;
}

TEST(AdaptedState, WithoutAProjectionBoxTenTimesTheIdealGainsIsTheLimit) {
  auto law = JointLaw::create(LawId::kMrac, testing::joint2_params(), kPeriod_s);
  ASSERT_TRUE(law.has_value());
  AdaptedState state = *law->adapted_state();
  const double phi = state.gains.phi_v_per_deg;  // the largest of joint 2's ideal gains
  state.gains.phi_v_per_deg = 9.0 * phi;
  EXPECT_TRUE(law->check_adapted_state(state).has_value());
  state.gains.phi_v_per_deg = 11.0 * phi;
  const auto ok = law->check_adapted_state(state);
  ASSERT_FALSE(ok.has_value());
  EXPECT_NE(ok.error().message.find("phi_v_per_deg"), std::string::npos) << ok.error().message;
}

}  // namespace
}  // namespace mrac::control
