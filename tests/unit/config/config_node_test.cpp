#include "mrac/config/config_node.hpp"

#include <gtest/gtest.h>

namespace mrac::config {
namespace {

ConfigNode parse(const std::string& text) {
  auto node = ConfigNode::parse(text, "test.yaml");
  EXPECT_TRUE(node.has_value()) << (node ? "" : node.error().message);
  return *node;
}

TEST(ConfigNode, ReadsCheckedNumber) {
  const auto root = parse("period_s: 0.01\n");
  auto period = root.number("period_s", 1e-4, 1.0);
  ASSERT_TRUE(period.has_value());
  EXPECT_DOUBLE_EQ(*period, 0.01);
}

TEST(ConfigNode, OutOfRangeNamesFileKeyValueAndRange) {
  const auto root = parse("joint:\n  gear_ratio: -3\n");
  auto joint = root.child("joint");
  ASSERT_TRUE(joint.has_value());
  auto ratio = joint->number("gear_ratio", 1.0, 1000.0);
  ASSERT_FALSE(ratio.has_value());
  EXPECT_EQ(ratio.error().message, "test.yaml: joint.gear_ratio: -3 is out of range [1, 1000]");
}

TEST(ConfigNode, MissingKeyIsNamed) {
  const auto root = parse("a: 1\n");
  auto value = root.number("period_s");
  ASSERT_FALSE(value.has_value());
  EXPECT_EQ(value.error().message, "test.yaml: period_s: missing required key");
}

TEST(ConfigNode, WrongTypeIsNamed) {
  const auto root = parse("period_s: fast\nlist: [1, 2]\n");
  auto value = root.number("period_s");
  ASSERT_FALSE(value.has_value());
  EXPECT_EQ(value.error().message, "test.yaml: period_s: 'fast' is not a number");
  auto list = root.number("list");
  ASSERT_FALSE(list.has_value());
  EXPECT_NE(list.error().message.find("single value"), std::string::npos);
}

TEST(ConfigNode, NonFiniteNumberRejected) {
  const auto root = parse("gain: .nan\n");
  EXPECT_FALSE(root.number("gain").has_value());
}

TEST(ConfigNode, ListElementsCarryIndexInPath) {
  const auto root = parse("joints:\n  - id: 1\n  - id: 9\n");
  auto joints = root.list("joints");
  ASSERT_TRUE(joints.has_value());
  ASSERT_EQ(joints->size(), 2u);
  auto id = (*joints)[1].integer("id", 1, 4);
  ASSERT_FALSE(id.has_value());
  EXPECT_EQ(id.error().message, "test.yaml: joints[1].id: 9 is out of range [1, 4]");
}

TEST(ConfigNode, ChoiceListsAllowedValues) {
  const auto root = parse("law: lqr\n");
  auto law = root.choice("law", {"mrac", "pid"});
  ASSERT_FALSE(law.has_value());
  EXPECT_EQ(law.error().message, "test.yaml: law: 'lqr' is not one of: mrac, pid");
}

TEST(ConfigNode, AllowOnlyCatchesTypos) {
  const auto root = parse("kp_v_per_deg: 1\nkp_v_per_dge: 2\n");
  auto check = root.allow_only({"kp_v_per_deg"});
  ASSERT_FALSE(check.has_value());
  EXPECT_NE(check.error().message.find("kp_v_per_dge: unknown key"), std::string::npos);
}

TEST(ConfigNode, MissingFileIsClearError) {
  auto node = ConfigNode::load_file("/nonexistent/robot.yaml");
  ASSERT_FALSE(node.has_value());
  EXPECT_NE(node.error().message.find("/nonexistent/robot.yaml: cannot open"), std::string::npos);
}

TEST(ConfigNode, MalformedYamlNamesLine) {
  auto node = ConfigNode::parse("a: [1, 2\n", "bad.yaml");
  ASSERT_FALSE(node.has_value());
  EXPECT_NE(node.error().message.find("bad.yaml: invalid YAML at line"), std::string::npos);
}

TEST(ConfigNode, NumbersChecksCountAndRange) {
  const auto root = parse("inertia: [1.0, 2.0]\n");
  EXPECT_FALSE(root.numbers("inertia", 3).has_value());
  auto ok = root.numbers("inertia", 2, 0.0, 10.0);
  ASSERT_TRUE(ok.has_value());
  EXPECT_DOUBLE_EQ((*ok)[1], 2.0);
}

}  // namespace
}  // namespace mrac::config
