#include "mrac/config/arm_config.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "reference_arm.hpp"

namespace mrac::config {
namespace {

std::string reference_text() {
  std::ifstream file(sim::testing::kIdealArmFile);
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
  auto model = load_arm_model_file(sim::testing::kIdealArmFile);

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

TEST(ArmConfig, IdealFileHasEveryEffectOff) {
  auto model = load_arm_model_file(sim::testing::kIdealArmFile);

  ASSERT_TRUE(model.has_value()) << model.error().message;
  EXPECT_EQ(model->seed, 1U);
  for (const sim::JointParameters& joint : model->joints) {
    EXPECT_EQ(joint.position_noise_deg, 0.0);
    EXPECT_EQ(joint.drive_time_constant_s, 0.0);
    EXPECT_EQ(joint.drive_dead_time_s, 0.0);
    EXPECT_EQ(joint.joint_stiffness_nm_per_rad, 0.0);
    EXPECT_EQ(joint.backlash_deg, 0.0);
    EXPECT_EQ(joint.static_friction_nm, 0.0);
  }
}

TEST(ArmConfig, CalibratedFileLoadsWithItsEffectsOn) {
  auto model = load_arm_model_file(sim::testing::kArmFile);

  ASSERT_TRUE(model.has_value()) << model.error().message;
  for (const sim::JointParameters& joint : model->joints) {
    EXPECT_GT(joint.position_noise_deg, 0.0);
    EXPECT_GT(joint.drive_time_constant_s + joint.drive_dead_time_s, 0.0);
  }
}

TEST(ArmConfig, EffectKeysAreReadWithTheirUnits) {
  auto model = load_text(edited("initial_position_deg: 0\n",
                                "initial_position_deg: 0\n      position_noise_deg: 0.002\n"
                                "      drive_time_constant_s: 0.003\n"
                                "      drive_dead_time_s: 0.004\n"
                                "      joint_stiffness_nm_per_rad: 250\n"
                                "      joint_damping_nm_s_per_rad: 0.6\n"
                                "      backlash_deg: 0.05\n      static_friction_nm: 0.3\n"
                                "      stribeck_velocity_deg_s: 1.5\n"));

  ASSERT_TRUE(model.has_value()) << model.error().message;
  const sim::JointParameters& joint = model->joints[0];
  EXPECT_DOUBLE_EQ(joint.position_noise_deg, 0.002);
  EXPECT_DOUBLE_EQ(joint.drive_time_constant_s, 0.003);
  EXPECT_DOUBLE_EQ(joint.drive_dead_time_s, 0.004);
  EXPECT_DOUBLE_EQ(joint.joint_stiffness_nm_per_rad, 250.0);
  EXPECT_DOUBLE_EQ(joint.joint_damping_nm_s_per_rad, 0.6);
  EXPECT_DOUBLE_EQ(joint.backlash_deg, 0.05);
  EXPECT_DOUBLE_EQ(joint.static_friction_nm, 0.3);
  EXPECT_DOUBLE_EQ(joint.stribeck_velocity_deg_s, 1.5);
  EXPECT_EQ(model->joints[1].joint_stiffness_nm_per_rad, 0.0);
}

TEST(ArmConfig, BacklashWithoutStiffnessIsRejected) {
  auto model = load_text(
      edited("initial_position_deg: 0\n", "initial_position_deg: 0\n      backlash_deg: 0.1\n"));

  ASSERT_FALSE(model.has_value());
  EXPECT_NE(model.error().message.find("backlash_deg"), std::string::npos);
  EXPECT_NE(model.error().message.find("joint_stiffness_nm_per_rad > 0"), std::string::npos);
}

TEST(ArmConfig, StaticFrictionBelowCoulombIsRejected) {
  auto model = load_text(edited("initial_position_deg: 0\n",
                                "initial_position_deg: 0\n      static_friction_nm: 0.1\n"));

  ASSERT_FALSE(model.has_value());
  EXPECT_NE(model.error().message.find("static_friction_nm: 0.1"), std::string::npos)
      << model.error().message;
  EXPECT_NE(model.error().message.find("coulomb_friction_nm 0.2"), std::string::npos);
}

TEST(ArmConfig, SeedIsAWholeNumber) {
  auto seeded = load_text(edited("gravity_m_s2: 9.80665", "gravity_m_s2: 9.80665\n  seed: 42"));
  auto fractional =
      load_text(edited("gravity_m_s2: 9.80665", "gravity_m_s2: 9.80665\n  seed: 4.5"));

  ASSERT_TRUE(seeded.has_value()) << seeded.error().message;
  EXPECT_EQ(seeded->seed, 42U);
  ASSERT_FALSE(fractional.has_value());
  EXPECT_NE(fractional.error().message.find("seed"), std::string::npos);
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
