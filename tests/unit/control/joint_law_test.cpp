#include "mrac/control/joint_law.hpp"

#include <gtest/gtest.h>

#include <string>

#include "law_params.hpp"
#include "lti_plant.hpp"

namespace mrac::control {
namespace {

TEST(LawId, NamesRoundTrip) {
  EXPECT_EQ(law_name(LawId::kPid), "pid");
  EXPECT_EQ(law_name(LawId::kTdeNtsm), "tde_ntsm");
  EXPECT_EQ(law_name(LawId::kMrac), "mrac");
  EXPECT_EQ(law_name(LawId::kMracDr), "mrac_dr");
  for (LawId id : testing::kAllLaws) {
    EXPECT_EQ(parse_law_id(law_name(id)), id);
  }
  EXPECT_FALSE(parse_law_id("lqr").has_value());
  EXPECT_FALSE(parse_law_id("MRAC").has_value());
}

TEST(JointLaw, HoldsTheChosenLaw) {
  for (LawId id : testing::kAllLaws) {
    auto law = JointLaw::create(id, testing::joint2_params(), 0.01);
    ASSERT_TRUE(law.has_value()) << law.error().message;
    EXPECT_EQ(law->id(), id);
  }
}

// Stepping through JointLaw gives exactly what the concrete law gives.
template <class Concrete, class Params>
void expect_same_as_concrete(LawId id, const Params& params) {
  auto law = JointLaw::create(id, testing::joint2_params(), 0.01);
  auto concrete = Concrete::create(params, 0.01);
  ASSERT_TRUE(law.has_value() && concrete.has_value());
  testing::LtiPlant plant(5015.0, 30.6, 0.01, 0.0035);
  const testing::SineSum trajectory{{{30.0, 0.1}}};
  for (int k = 0; k < 200; ++k) {
    const MeasurementDeg x = plant.measure();
    const SetpointDeg setpoint = trajectory.at(k * 0.01);
    const LawOutput out = law->step(x, setpoint, 0.01);
    ASSERT_DOUBLE_EQ(out.voltage_v, concrete->step(x, setpoint, 0.01).voltage_v);
    plant.advance(out.voltage_v, 300.0);
  }
  EXPECT_DOUBLE_EQ(law->diagnostics().tracking_error_deg,
                   concrete->diagnostics().tracking_error_deg);
  EXPECT_DOUBLE_EQ(law->diagnostics().k1, concrete->diagnostics().k1);
}

TEST(JointLaw, StepsLikeTheConcreteLaw) {
  const LawParams p = testing::joint2_params();
  expect_same_as_concrete<Pid>(LawId::kPid, p.pid);
  expect_same_as_concrete<TdeNtsm>(LawId::kTdeNtsm, p.tde_ntsm);
  expect_same_as_concrete<Mrac>(LawId::kMrac, p.mrac);
  expect_same_as_concrete<MracDr>(LawId::kMracDr, p.mrac_dr);
}

TEST(JointLaw, ResetRestartsEveryLaw) {
  for (LawId id : testing::kAllLaws) {
    auto law = JointLaw::create(id, testing::joint2_params(), 0.01);
    auto fresh = JointLaw::create(id, testing::joint2_params(), 0.01);
    ASSERT_TRUE(law.has_value() && fresh.has_value());
    for (int k = 0; k < 50; ++k) {
      law->step({0.1 * k, 3.0}, {0.2 * k, 5.0, 1.0}, 0.01);
    }

    law->reset();

    EXPECT_DOUBLE_EQ(law->step({1.0, 2.0}, {1.5, 3.0, 0.0}, 0.01).voltage_v,
                     fresh->step({1.0, 2.0}, {1.5, 3.0, 0.0}, 0.01).voltage_v)
        << law_name(id);
  }
}

TEST(JointLaw, CreateErrorNamesTheLaw) {
  LawParams p = testing::joint2_params();
  p.mrac_dr.disturbance_bandwidth_rad_s = -1.0;

  auto law = JointLaw::create(LawId::kMracDr, p, 0.01);

  ASSERT_FALSE(law.has_value());
  EXPECT_EQ(law.error().message.rfind("mrac_dr: disturbance_bandwidth_rad_s: -1", 0), 0U)
      << law.error().message;
  EXPECT_TRUE(JointLaw::create(LawId::kPid, p, 0.01).has_value());  // other laws unaffected
  EXPECT_FALSE(validate(LawId::kMracDr, p).has_value());
}

}  // namespace
}  // namespace mrac::control
