#include "mrac/config/arm_config.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "reference_arm.hpp"

namespace mrac::config {
namespace {

std::string reference_text() {
  std::ifstream file(sim::testing::kArmFile);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

// The reference file with the first occurrence of `from` replaced by `to`.
std::string edited(const std::string& from, const std::string& to) {
  std::string text = reference_text();
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) {
    text.replace(at, from.size(), to);
  }
  return text;
}

Result<sim::ArmModel> load_text(const std::string& text) {
  auto root = ConfigNode::parse(text, "arm4.yaml");
  if (!root) {
    return std::unexpected(root.error());
  }
  return load_arm_model(*root);
}

TEST(ArmConfig, ReferenceFileLoads) {
  auto model = load_arm_model_file(sim::testing::kArmFile);

  ASSERT_TRUE(model.has_value()) << model.error().message;
  EXPECT_DOUBLE_EQ(model->joints[0].gear_ratio, 53.0);
  EXPECT_DOUBLE_EQ(model->joints[3].gear_ratio, 33.0);
  EXPECT_DOUBLE_EQ(model->joints[2].torque_constant_nm_per_a, 0.0538);
  EXPECT_DOUBLE_EQ(model->joints[1].encoder_resolution_deg, 0.0035);
  EXPECT_DOUBLE_EQ(model->links[0].mass_kg, 0.65);
  EXPECT_DOUBLE_EQ(model->links[2].inertia_z_kg_m2, 1.0e-4);
  EXPECT_DOUBLE_EQ(model->driver_gain_v_per_v, 4.8);
  EXPECT_DOUBLE_EQ(model->gear_efficiency, 0.70);
  EXPECT_LE(model->max_step_s, 0.5e-3);
}

TEST(ArmConfig, BadValueNamesTheKey) {
  auto model = load_text(edited("gear_ratio: 53", "gear_ratio: -3"));

  ASSERT_FALSE(model.has_value());
  EXPECT_EQ(model.error().message,
            "arm4.yaml: arm.joints[0].gear_ratio: -3 is out of range [1, 1000]");
}

TEST(ArmConfig, UnknownKeyIsRejected) {
  auto model =
      load_text(edited("      gear_ratio: 33\n", "      gear_ratio: 33\n      gear_ration: 33\n"));

  ASSERT_FALSE(model.has_value());
  EXPECT_NE(model.error().message.find("arm.joints[3].gear_ration: unknown key"), std::string::npos)
      << model.error().message;
}

TEST(ArmConfig, DuplicateJointIdIsRejected) {
  auto model = load_text(edited("- id: 4 ", "- id: 3 "));

  ASSERT_FALSE(model.has_value());
  EXPECT_NE(model.error().message.find("arm.joints[3].id: duplicate id 3"), std::string::npos)
      << model.error().message;
}

TEST(ArmConfig, JointIdOutsideOneToFourIsRejected) {
  auto model = load_text(edited("- id: 4 ", "- id: 5 "));

  ASSERT_FALSE(model.has_value());
  EXPECT_NE(model.error().message.find("arm.joints[3].id: 5 is out of range [1, 4]"),
            std::string::npos)
      << model.error().message;
}

TEST(ArmConfig, WrongNumberOfJointsIsRejected) {
  const std::string text = reference_text();
  const auto last_joint = text.find("    - id: 4 ");
  ASSERT_NE(last_joint, std::string::npos);

  auto model = load_text(text.substr(0, last_joint));

  ASSERT_FALSE(model.has_value());
  EXPECT_NE(model.error().message.find("arm.joints: must list exactly 4 entries, not 3"),
            std::string::npos)
      << model.error().message;
}

TEST(ArmConfig, InvertedLimitsAreRejected) {
  auto model = load_text(edited("max_position_deg: 170", "max_position_deg: -175"));

  ASSERT_FALSE(model.has_value());
  EXPECT_NE(model.error().message.find("arm.joints[0].max_position_deg"), std::string::npos)
      << model.error().message;
}

TEST(ArmConfig, StepAboveHalfAMillisecondIsRejected) {
  auto model = load_text(edited("max_step_s: 0.0005", "max_step_s: 0.001"));

  ASSERT_FALSE(model.has_value());
  EXPECT_NE(model.error().message.find("arm.max_step_s: 0.001 is out of range"), std::string::npos)
      << model.error().message;
}

TEST(ArmConfig, OtherTopLevelSectionsAreIgnored) {
  auto model = load_text(reference_text() + "\nanother_section:\n  anything: 1\n");

  EXPECT_TRUE(model.has_value()) << model.error().message;
}

TEST(ArmConfig, MissingArmSectionIsNamed) {
  auto model = load_text("drives:\n  anything: 1\n");

  ASSERT_FALSE(model.has_value());
  EXPECT_EQ(model.error().message, "arm4.yaml: arm: missing required section");
}

}  // namespace
}  // namespace mrac::config
