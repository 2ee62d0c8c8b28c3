// The warm-start file (mrac/config/warm_start.hpp): an exact round trip, and a named error for
// every kind of bad file.
#include "mrac/config/warm_start.hpp"

#include <gtest/gtest.h>

#include <string>

namespace mrac::config {
namespace {

control::LawParams joint2_params() {
  control::LawParams p;
  p.mrac.reference_model = {16.5, 0.9103};
  p.mrac.nominal = {5015.0, 30.6};
  p.mrac.adaptation.gamma1 = 1e-3;
  p.mrac.adaptation.gamma2 = 5e-4;
  p.mrac.adaptation.p12 = 6e-3;
  p.mrac.adaptation.p22 = 8e-4;
  p.mrac_dr.mrac = p.mrac;
  p.mrac_dr.mrac.adaptation.projection =
      control::GainBounds{.min = {-0.2, -0.03, 0.01}, .max = {-0.01, 0.03, 0.2}};
  p.mrac_dr.disturbance_bandwidth_rad_s = 150.0;
  p.mrac_dr.disturbance_limit_v = 3.0;
  p.tde_ntsm = {.inertia_v_s2_per_deg = 9.1e-5,
                .exponent_a = 21,
                .exponent_b = 19,
                .surface_gain_c = 0.08,
                .switching_gain_deg_s2 = 180.0,
                .boundary_layer_deg = 4.0};
  p.pid.gains = {0.17, 0.0, 0.004};
  return p;
}

control::JointLaw law(control::LawId id) {
  return *control::JointLaw::create(id, joint2_params(), 0.01);
}

WarmStartRecord good_record() {
  return {.joint_id = 2,
          .law = control::LawId::kMracDr,
          .saved_ns = 1'797'000'000'123'456'789,
          .state = {.gains = {-0.054312345678901234, 1.2345678901234567e-4, 0.0538},
                    .disturbance_estimate_deg_s2 = -812.25,
                    .model = {5015.0, 30.6, 0.0}}};
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

std::string error_of(const std::string& text) {
  auto record = parse_warm_start(text, "j2.yaml");
  if (!record) {
    return record.error().message;
  }
  auto ok = check_warm_start(*record, 2, law(control::LawId::kMracDr), "j2.yaml");
  return ok ? std::string() : ok.error().message;
}

TEST(WarmStartFile, RoundTripsExactly) {
  const WarmStartRecord in = good_record();
  auto out = parse_warm_start(format_warm_start(in), "j2.yaml");
  ASSERT_TRUE(out.has_value()) << out.error().message;
  EXPECT_EQ(out->joint_id, 2);
  EXPECT_EQ(out->law, control::LawId::kMracDr);
  EXPECT_EQ(out->saved_ns, in.saved_ns);
  EXPECT_EQ(out->state.gains.k1_v_per_deg, in.state.gains.k1_v_per_deg);
  EXPECT_EQ(out->state.gains.k2_v_s_per_deg, in.state.gains.k2_v_s_per_deg);
  EXPECT_EQ(out->state.gains.phi_v_per_deg, in.state.gains.phi_v_per_deg);
  EXPECT_EQ(out->state.disturbance_estimate_deg_s2, in.state.disturbance_estimate_deg_s2);
  EXPECT_EQ(out->state.model.damping_per_s, in.state.model.damping_per_s);
  EXPECT_EQ(error_of(format_warm_start(in)), "");
}

TEST(WarmStartFile, TheWrongJointIsNamed) {
  WarmStartRecord r = good_record();
  r.joint_id = 3;
  EXPECT_EQ(error_of(format_warm_start(r)),
            "j2.yaml: joint: the state is joint 3's, this controller is joint 2's");
}

TEST(WarmStartFile, TheWrongLawIsNamed) {
  WarmStartRecord r = good_record();
  r.law = control::LawId::kMrac;
  EXPECT_EQ(error_of(format_warm_start(r)),
            "j2.yaml: law: the state is mrac's, this controller runs mrac_dr");
}

TEST(WarmStartFile, NanAndInfAreNamed) {
  const std::string text = format_warm_start(good_record());
  for (const char* bad : {".nan", ".inf", "-.inf"}) {
    const std::string message =
        error_of(replace(text, "phi_v_per_deg: 0.0538", std::string("phi_v_per_deg: ") + bad));
    EXPECT_NE(message.find("phi_v_per_deg"), std::string::npos) << bad << ": " << message;
  }
}

TEST(WarmStartFile, GainsOutsideTheProjectionBoxAreNamed) {
  WarmStartRecord r = good_record();
  r.state.gains.phi_v_per_deg = 0.5;
  const std::string message = error_of(format_warm_start(r));
  EXPECT_NE(message.find("j2.yaml: phi_v_per_deg: 0.5 lies outside [0.01, 0.2]"), std::string::npos)
      << message;
}

TEST(WarmStartFile, AnotherModelIsNamed) {
  WarmStartRecord r = good_record();
  r.state.model.damping_per_s = 25.0;
  const std::string message = error_of(format_warm_start(r));
  EXPECT_NE(message.find("model.damping_per_s: 25 is not the configured nominal model's 30.6"),
            std::string::npos)
      << message;
}

TEST(WarmStartFile, MissingUnknownAndMalformedKeysAreNamed) {
  const std::string text = format_warm_start(good_record());
  EXPECT_NE(error_of(replace(text, "k2_v_s_per_deg:", "k2_v_s_per_dge:")).find("k2_v_s_per_dge"),
            std::string::npos);
  EXPECT_NE(error_of(replace(text, "law: mrac_dr", "law: lqr")).find("law"), std::string::npos);
  EXPECT_NE(error_of(replace(text, "format: mrac-warm-start-1", "format: v0")).find("format"),
            std::string::npos);
  EXPECT_NE(error_of(replace(text, "joint: 2", "joint: 7")).find("joint"), std::string::npos);
  EXPECT_NE(error_of("k1_v_per_deg: [1, 2\n").find("j2.yaml"), std::string::npos);
  EXPECT_NE(error_of("").find("j2.yaml"), std::string::npos);
}

TEST(WarmStartFile, AMissingFileIsNamed) {
  auto record = load_warm_start_file("/nonexistent/mrac-joint-2.yaml");
  ASSERT_FALSE(record.has_value());
  EXPECT_NE(record.error().message.find("/nonexistent/mrac-joint-2.yaml"), std::string::npos);
}

}  // namespace
}  // namespace mrac::config
