#include "mrac/config/control_config.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "mrac/control/joint_law.hpp"

namespace mrac::config {
namespace {

const std::string kPaperYaml = std::string(MRAC_SOURCE_DIR) + "/deploy/control/paper.yaml";

std::string paper_text() {
  std::ifstream file(kPaperYaml);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

// paper.yaml with the first occurrence of `from` replaced by `to`.
Result<ControlConfig> load_edited(const std::string& from, const std::string& to) {
  std::string text = paper_text();
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  auto root = ConfigNode::parse(text, "test.yaml");
  if (!root) {
    return std::unexpected(root.error());
  }
  return load_control_config(*root);
}

TEST(ControlConfig, LoadsThePaperParameters) {
  auto config = load_control_config_file(kPaperYaml);
  ASSERT_TRUE(config.has_value()) << config.error().message;

  EXPECT_DOUBLE_EQ(config->voltage_limit_v, 5.0);
  EXPECT_DOUBLE_EQ(config->reference_model.natural_frequency_rad_s, 16.5);
  EXPECT_DOUBLE_EQ(config->reference_model.damping_ratio, 0.9103);
  ASSERT_EQ(config->joints.size(), 4U);
  const control::LawParams& j1 = config->joints[0];
  EXPECT_DOUBLE_EQ(j1.pid.gains.kp_v_per_deg, 0.552);
  EXPECT_DOUBLE_EQ(j1.pid.gains.kd_v_s_per_deg, 0.006);
  EXPECT_DOUBLE_EQ(j1.tde_ntsm.inertia_v_s2_per_deg, 4.2e-4);
  EXPECT_EQ(j1.tde_ntsm.exponent_a, 19);
  EXPECT_EQ(j1.tde_ntsm.exponent_b, 15);
  EXPECT_DOUBLE_EQ(j1.mrac.adaptation.gamma1, 5e-3);
  EXPECT_DOUBLE_EQ(j1.mrac.nominal.gain_deg_s2_per_v, 2386.4);
  EXPECT_DOUBLE_EQ(config->joints[1].mrac.nominal.gravity_stiffness_per_s2, 26.0);
  // mrac_dr's own, datasheet-level nominal model.
  EXPECT_DOUBLE_EQ(j1.mrac_dr.mrac.nominal.gain_deg_s2_per_v, 2556.9);
  EXPECT_DOUBLE_EQ(config->joints[3].mrac_dr.mrac.nominal.damping_per_s, 118.68);
  EXPECT_EQ(j1.mrac.reference_model.hold, control::InputHold::kZeroOrder);
  EXPECT_FALSE(j1.mrac.adaptation.projection.has_value());
  EXPECT_EQ(j1.mrac_dr.mrac.reference_model.hold, control::InputHold::kFirstOrder);
  EXPECT_TRUE(j1.mrac_dr.mrac.adaptation.projection.has_value());
  EXPECT_DOUBLE_EQ(j1.mrac_dr.mrac.voltage_limit_v, 5.0);
  const control::LawParams& j4 = config->joints[3];
  EXPECT_DOUBLE_EQ(j4.mrac.adaptation.p22, 1e-3);
  EXPECT_DOUBLE_EQ(j4.tde_ntsm.surface_gain_c, 0.95);
  EXPECT_DOUBLE_EQ(j4.mrac_dr.disturbance_bandwidth_rad_s, 150.0);
}

// mrac_dr's own reference model and observer command delay (docs/mrac_dr.md, "Retuned on the
// calibrated arm"); absent, the shared reference model and no delay.
TEST(ControlConfig, MracDrMayHaveItsOwnReferenceModelAndObserverDelay) {
  auto paper = load_control_config_file(kPaperYaml);
  ASSERT_TRUE(paper.has_value()) << paper.error().message;
  const control::LawParams& j1 = paper->joints[0];
  EXPECT_DOUBLE_EQ(j1.mrac_dr.mrac.reference_model.natural_frequency_rad_s, 16.5);
  EXPECT_DOUBLE_EQ(j1.mrac_dr.mrac.reference_model.damping_ratio, 1.2);
  EXPECT_EQ(j1.mrac_dr.mrac.reference_model.hold, control::InputHold::kFirstOrder);
  EXPECT_DOUBLE_EQ(j1.mrac.reference_model.damping_ratio, 0.9103);  // mrac: the shared one
  EXPECT_DOUBLE_EQ(j1.mrac_dr.observer_command_delay_s, 0.01);
  const control::LawParams& j2 = paper->joints[1];
  EXPECT_DOUBLE_EQ(j2.mrac_dr.mrac.reference_model.natural_frequency_rad_s, 16.5);
  EXPECT_DOUBLE_EQ(j2.mrac_dr.mrac.reference_model.damping_ratio, 0.9103);
  EXPECT_DOUBLE_EQ(j2.mrac_dr.observer_command_delay_s, 0.0);
  // Joint 4's loop comes from its measured ultimate gain (below); the configured model is the
  // shared one, and its observer pairs with the commands of one period earlier.
  const control::LawParams& j4 = paper->joints[3];
  EXPECT_DOUBLE_EQ(j4.mrac_dr.mrac.reference_model.natural_frequency_rad_s, 16.5);
  EXPECT_DOUBLE_EQ(j4.mrac_dr.observer_command_delay_s, 0.01);

  auto bad_ratio = load_edited("        damping_ratio: 1.2\n", "        damping_ratio: 0.01\n");
  ASSERT_FALSE(bad_ratio.has_value());
  EXPECT_NE(bad_ratio.error().message.find("mrac_dr.reference_model.damping_ratio"),
            std::string::npos)
      << bad_ratio.error().message;
  auto bad_delay = load_edited("observer_command_delay_s: 0.01", "observer_command_delay_s: 0.9");
  ASSERT_FALSE(bad_delay.has_value());
  EXPECT_NE(bad_delay.error().message.find("observer_command_delay_s"), std::string::npos)
      << bad_delay.error().message;
}

TEST(ControlConfig, GravityStiffnessIsReadAndMracDrHasItsOwnNominalModel) {
  auto config = load_edited("    nominal_gravity_stiffness_per_s2: 0.0\n",
                            "    nominal_gravity_stiffness_per_s2: 12.5\n");
  auto own = load_edited(
      "      nominal_gain_deg_s2_per_v: 2556.9     # datasheet estimate (above)\n"
      "      nominal_damping_per_s: 84.31\n",
      "      nominal_gain_deg_s2_per_v: 2500\n      nominal_damping_per_s: 60\n");

  ASSERT_TRUE(config.has_value()) << config.error().message;
  EXPECT_DOUBLE_EQ(config->joints[0].mrac.nominal.gravity_stiffness_per_s2, 12.5);
  EXPECT_DOUBLE_EQ(config->joints[0].mrac_dr.mrac.nominal.gravity_stiffness_per_s2, 0.0);
  EXPECT_DOUBLE_EQ(config->joints[1].mrac.nominal.gravity_stiffness_per_s2, 26.0);
  ASSERT_TRUE(own.has_value()) << own.error().message;
  EXPECT_DOUBLE_EQ(own->joints[0].mrac_dr.mrac.nominal.gain_deg_s2_per_v, 2500.0);
  EXPECT_DOUBLE_EQ(own->joints[0].mrac_dr.mrac.nominal.damping_per_s, 60.0);
  EXPECT_DOUBLE_EQ(own->joints[0].mrac.nominal.gain_deg_s2_per_v, 2386.4);
}

// Commissioning writes the standard errors of K0 and a0; absent means unknown.
TEST(ControlConfig, MracDrNominalStandardErrorsAreOptional) {
  auto absent = load_control_config_file(kPaperYaml);
  auto given = load_edited("      nominal_damping_per_s: 84.31\n",
                           "      nominal_damping_per_s: 84.31\n"
                           "      nominal_gain_stderr_deg_s2_per_v: 120.5\n"
                           "      nominal_damping_stderr_per_s: 4.25\n");
  auto negative = load_edited("      nominal_damping_per_s: 84.31\n",
                              "      nominal_damping_per_s: 84.31\n"
                              "      nominal_gain_stderr_deg_s2_per_v: -1\n");

  ASSERT_TRUE(absent.has_value()) << absent.error().message;
  EXPECT_FALSE(absent->joints[0].mrac_dr.confidence.gain_stderr_deg_s2_per_v.has_value());
  EXPECT_FALSE(absent->joints[0].mrac_dr.confidence.damping_stderr_per_s.has_value());
  ASSERT_TRUE(given.has_value()) << given.error().message;
  const control::NominalModelConfidence& confidence = given->joints[0].mrac_dr.confidence;
  ASSERT_TRUE(confidence.gain_stderr_deg_s2_per_v.has_value());
  EXPECT_DOUBLE_EQ(*confidence.gain_stderr_deg_s2_per_v, 120.5);
  ASSERT_TRUE(confidence.damping_stderr_per_s.has_value());
  EXPECT_DOUBLE_EQ(*confidence.damping_stderr_per_s, 4.25);
  EXPECT_FALSE(given->joints[1].mrac_dr.confidence.gain_stderr_deg_s2_per_v.has_value());
  ASSERT_FALSE(negative.has_value());
  EXPECT_NE(negative.error().message.find("joints[0].mrac_dr.nominal_gain_stderr_deg_s2_per_v"),
            std::string::npos)
      << negative.error().message;
}

TEST(ControlConfig, ObserverBackoffIsReadAndItsFloorChecked) {
  auto paper = load_control_config_file(kPaperYaml);
  ASSERT_TRUE(paper.has_value()) << paper.error().message;
  EXPECT_DOUBLE_EQ(paper->joints[0].mrac_dr.observer_backoff_limit_v, 0.0);
  EXPECT_DOUBLE_EQ(paper->joints[1].mrac_dr.observer_backoff_limit_v, 0.05);
  EXPECT_DOUBLE_EQ(paper->joints[1].mrac_dr.observer_min_bandwidth_rad_s, 10.0);
  // A floor above the observer's bandwidth is an error once the back-off is on.
  auto high_floor = load_edited("      observer_backoff_limit_v: 0.0\n",
                                "      observer_backoff_limit_v: 0.1\n"
                                "      observer_min_bandwidth_rad_s: 500.0\n");
  ASSERT_FALSE(high_floor.has_value());
  EXPECT_NE(high_floor.error().message.find("observer_min_bandwidth_rad_s"), std::string::npos)
      << high_floor.error().message;
}

// mrac_dr's loop from the measured ultimate gain (docs/mrac_dr.md): on for joints 3 and 4 in
// paper.yaml with mrac-zn-tune's measurement, off (and without a measurement) on joints 1-2.
TEST(ControlConfig, LoopFromUltimateGainIsReadWithItsMeasurement) {
  auto paper = load_control_config_file(kPaperYaml);
  ASSERT_TRUE(paper.has_value()) << paper.error().message;
  const control::UltimateGainLoopParams& j4 = paper->joints[3].mrac_dr.loop_from_ultimate_gain;
  EXPECT_TRUE(j4.on());
  EXPECT_DOUBLE_EQ(j4.gain_fraction, 0.5);
  EXPECT_DOUBLE_EQ(j4.max_bandwidth_fraction, 0.8);
  EXPECT_DOUBLE_EQ(j4.max_gain_fraction, 0.5);
  EXPECT_DOUBLE_EQ(j4.velocity_gain_fraction, 0.05);
  EXPECT_DOUBLE_EQ(j4.damping_ratio, 0.0);  // the configured reference model's
  ASSERT_TRUE(j4.measured.has_value());
  EXPECT_DOUBLE_EQ(j4.measured->gain_v_per_deg, 0.2124);
  EXPECT_DOUBLE_EQ(j4.measured->period_s, 0.104);
  const control::UltimateGainLoopParams& j3 = paper->joints[2].mrac_dr.loop_from_ultimate_gain;
  EXPECT_TRUE(j3.on());
  EXPECT_DOUBLE_EQ(j3.velocity_gain_fraction, 0.0);
  ASSERT_TRUE(j3.measured.has_value());
  EXPECT_DOUBLE_EQ(j3.measured->period_s, 0.206);
  const control::UltimateGainLoopParams& j2 = paper->joints[1].mrac_dr.loop_from_ultimate_gain;
  EXPECT_FALSE(j2.on());
  EXPECT_FALSE(j2.measured.has_value());
}

TEST(ControlConfig, LoopFromUltimateGainNamesABadOrMissingMeasurement) {
  auto half = load_edited("        measured_ultimate_period_s: 0.206", "");
  ASSERT_FALSE(half.has_value());
  EXPECT_NE(half.error().message.find("loop_from_ultimate_gain.measured_ultimate_period_s"),
            std::string::npos)
      << half.error().message;
  auto neither = load_edited(
      "        measured_ultimate_gain_v_per_deg: 0.2463   # MEASURED: mrac-zn-tune on arm4.yaml, "
      "100 Hz\n        measured_ultimate_period_s: 0.206",
      "");
  ASSERT_FALSE(neither.has_value());
  EXPECT_NE(neither.error().message.find("no measurement"), std::string::npos)
      << neither.error().message;
  auto negative = load_edited("measured_ultimate_gain_v_per_deg: 0.2463",
                              "measured_ultimate_gain_v_per_deg: -0.2");
  ASSERT_FALSE(negative.has_value());
  EXPECT_NE(negative.error().message.find("measured_ultimate_gain_v_per_deg"), std::string::npos)
      << negative.error().message;
  auto fraction = load_edited("gain_fraction: 0.5", "gain_fraction: 2.0");
  ASSERT_FALSE(fraction.has_value());
  EXPECT_NE(fraction.error().message.find("loop_from_ultimate_gain.gain_fraction"),
            std::string::npos)
      << fraction.error().message;
  auto unknown = load_edited("        gain_fraction: 0.5", "        gain_fraction: 0.5\n        ku: 1");
  ASSERT_FALSE(unknown.has_value());
  EXPECT_NE(unknown.error().message.find("ku"), std::string::npos) << unknown.error().message;
}

TEST(ControlConfig, LoopGuardIsReadWithTheJointsPidAsItsFallback) {
  // Off in paper.yaml; joint 3 carries the Monte-Carlo's keys commented out.
  auto plain = load_control_config_file(kPaperYaml);
  ASSERT_TRUE(plain.has_value()) << plain.error().message;
  for (const auto& joint : plain->joints) {
    EXPECT_DOUBLE_EQ(joint.mrac_dr.loop_guard.trip_error_deg, 0.0);
  }
  auto paper = load_edited(
      "      # loop_guard_error_deg: 3.0\n      # loop_guard_budget_deg_s: 0.1\n",
      "      loop_guard_error_deg: 3.0\n      loop_guard_budget_deg_s: 0.1\n");
  ASSERT_TRUE(paper.has_value()) << paper.error().message;
  const control::LoopGuardParams& guard = paper->joints[2].mrac_dr.loop_guard;
  EXPECT_DOUBLE_EQ(guard.trip_error_deg, 3.0);
  EXPECT_DOUBLE_EQ(guard.trip_budget_deg_s, 0.1);
  EXPECT_DOUBLE_EQ(guard.blend_s, 0.05);                      // the default
  EXPECT_DOUBLE_EQ(guard.fallback.gains.kp_v_per_deg, 0.15);  // joint 3's pid: (Table 1)
  EXPECT_DOUBLE_EQ(guard.fallback.gains.kd_v_s_per_deg, 0.0039);
  EXPECT_DOUBLE_EQ(guard.fallback.voltage_limit_v, 5.0);
  auto negative =
      load_edited("      # loop_guard_error_deg: 3.0\n      # loop_guard_budget_deg_s: 0.1\n",
                  "      loop_guard_error_deg: 3.0\n      loop_guard_budget_deg_s: -0.1\n");
  ASSERT_FALSE(negative.has_value());
  EXPECT_NE(negative.error().message.find("joints[2].mrac_dr.loop_guard_budget_deg_s"),
            std::string::npos)
      << negative.error().message;
}

TEST(ControlConfig, EveryLawOfEveryJointCreatesAtBothRates) {
  auto config = load_control_config_file(kPaperYaml);
  ASSERT_TRUE(config.has_value()) << config.error().message;
  for (const control::LawParams& joint : config->joints) {
    for (control::LawId id : {control::LawId::kPid, control::LawId::kTdeNtsm, control::LawId::kMrac,
                              control::LawId::kMracDr}) {
      for (double period_s : {0.01, 0.001}) {
        auto law = control::JointLaw::create(id, joint, period_s);
        EXPECT_TRUE(law.has_value()) << law.error().message;
      }
    }
  }
}

// The mrac_dr projection box leaves room for a nominal model that is off by ±30%.
TEST(ControlConfig, MracDrAcceptsNominalModelsOffByThirtyPercent) {
  auto config = load_control_config_file(kPaperYaml);
  ASSERT_TRUE(config.has_value()) << config.error().message;
  for (const control::LawParams& joint : config->joints) {
    for (double gain_factor : {0.7, 1.3}) {
      for (double damping_factor : {0.7, 1.3}) {
        control::MracDrParams p = joint.mrac_dr;
        p.mrac.nominal.gain_deg_s2_per_v *= gain_factor;
        p.mrac.nominal.damping_per_s *= damping_factor;
        auto law = control::MracDr::create(p, 0.01);
        EXPECT_TRUE(law.has_value()) << law.error().message;
      }
    }
  }
}

TEST(ControlConfig, OutOfRangeNamesFileKeyValueAndRange) {
  auto config = load_edited("gamma1: 5.0e-3", "gamma1: -1");

  ASSERT_FALSE(config.has_value());
  EXPECT_EQ(config.error().message,
            "test.yaml: joints[0].mrac.gamma1: -1 is out of range [0, 1000]");
}

TEST(ControlConfig, UnknownKeyIsRejected) {
  auto config = load_edited("kp_v_per_deg: 0.17", "kp_v_per_dge: 0.17");

  ASSERT_FALSE(config.has_value());
  EXPECT_NE(config.error().message.find("joints[1].pid.kp_v_per_dge: unknown key"),
            std::string::npos)
      << config.error().message;
}

TEST(ControlConfig, InitialGainsMustBeNominalOrZero) {
  auto config = load_edited("initial_gains: nominal", "initial_gains: ideal");

  ASSERT_FALSE(config.has_value());
  EXPECT_EQ(config.error().message,
            "test.yaml: joints[0].mrac.initial_gains: 'ideal' is not one of: nominal, zero");
}

TEST(ControlConfig, CrossFieldErrorsNameJointAndLaw) {
  auto config = load_edited("exponent_a: 21", "exponent_a: 20");

  ASSERT_FALSE(config.has_value());
  EXPECT_EQ(config.error().message,
            "test.yaml: joints[1]: tde_ntsm: exponent_a: 20 must be a positive odd integer");
}

TEST(ControlConfig, ProjectionMustHoldTheInitialGains) {
  auto config = load_edited("k1_v_per_deg: [-0.426, -0.0266]", "k1_v_per_deg: [-0.05, -0.0266]");

  ASSERT_FALSE(config.has_value());
  EXPECT_NE(config.error().message.find("joints[0]: mrac_dr: initial gains"), std::string::npos)
      << config.error().message;
}

TEST(ControlConfig, ProjectionMinAboveMaxIsAnError) {
  auto config = load_edited("phi_v_per_deg: [0.0266, 0.426]", "phi_v_per_deg: [0.426, 0.0266]");

  ASSERT_FALSE(config.has_value());
  EXPECT_EQ(config.error().message,
            "test.yaml: joints[0].mrac_dr.projection.phi_v_per_deg: [min, max] with min > max");
}

TEST(ControlConfig, MissingSectionIsNamed) {
  auto config = load_edited("    tde_ntsm:                 # Table 1", "    tde_nstm:");

  ASSERT_FALSE(config.has_value());
  EXPECT_NE(config.error().message.find("joints[0]"), std::string::npos) << config.error().message;
}

TEST(ControlConfig, MissingFileIsAClearError) {
  auto config = load_control_config_file("/nonexistent/control.yaml");

  ASSERT_FALSE(config.has_value());
  EXPECT_NE(config.error().message.find("/nonexistent/control.yaml: cannot open"),
            std::string::npos);
}

TEST(ControlConfig, JointParamsNamesTheFileWhenItHasFewerJoints) {
  std::string text = paper_text();
  text.resize(
      text.find("  # ---------------------------------------------------------------- joint 4"));
  auto root = ConfigNode::parse(text, "three.yaml");
  ASSERT_TRUE(root.has_value()) << root.error().message;
  auto config = load_control_config(*root);
  ASSERT_TRUE(config.has_value()) << config.error().message;
  ASSERT_EQ(config->joints.size(), 3U);

  EXPECT_TRUE(joint_params(*config, 3).has_value());
  for (const std::int64_t joint_id : {4, 0, -1}) {
    auto params = joint_params(*config, joint_id);
    ASSERT_FALSE(params.has_value()) << joint_id;
    EXPECT_EQ(params.error().message, "three.yaml: joints: the file has 3 joints, joint " +
                                          std::to_string(joint_id) + " asked");
  }
}

}  // namespace
}  // namespace mrac::config
