#include "commission_output.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "mrac/config/control_config.hpp"

namespace mrac::commission {
namespace {

std::string paper_yaml() {
  std::ifstream in(std::string(MRAC_SOURCE_DIR) + "/deploy/control/paper.yaml");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<ident::JointModel> models() {
  std::vector<ident::JointModel> out;
  for (int id = 1; id <= 4; ++id) {
    ident::JointModel m;
    m.joint_id = id;
    m.model.gain_deg_s2_per_v = {1000.0 * id, 10.0 * id};
    m.model.damping_per_s = {30.0 + id, 0.5};
    m.model.gravity_stiffness_per_s2 = {id == 1 ? 0.0 : 20.0, 1.0};
    m.model.dead_time_s = {0.01, 0.001};
    out.push_back(m);
  }
  return out;
}

// paper.yaml's mrac_dr reference model per joint (mrac_dr may have its own per joint).
std::vector<control::ReferenceModelParams> references() {
  auto config =
      config::load_control_config_file(std::string(MRAC_SOURCE_DIR) + "/deploy/control/paper.yaml");
  std::vector<control::ReferenceModelParams> out;
  if (config) {
    for (const control::LawParams& joint : config->joints) {
      out.push_back(joint.mrac_dr.mrac.reference_model);
    }
  }
  return out;
}

TEST(CommissionOutputTest, TheControlYamlLoadsWithTheCommissionedModelsEverywhere) {
  const auto refs = references();
  ASSERT_EQ(refs.size(), 4U) << "deploy/control/paper.yaml does not load";
  auto text =
      commissioned_control_yaml(paper_yaml(), models(), refs, StderrKeys::kAsComments, "test");
  ASSERT_TRUE(text.has_value()) << text.error().message;
  auto root = config::ConfigNode::parse(*text, "commissioned");
  ASSERT_TRUE(root.has_value()) << root.error().message;
  auto config = config::load_control_config(*root);
  ASSERT_TRUE(config.has_value()) << config.error().message;
  for (std::size_t j = 0; j < 4; ++j) {
    const control::LawParams& law = config->joints[j];
    EXPECT_DOUBLE_EQ(law.mrac.nominal.gain_deg_s2_per_v, 1000.0 * static_cast<double>(j + 1));
    EXPECT_DOUBLE_EQ(law.mrac_dr.mrac.nominal.gain_deg_s2_per_v,
                     1000.0 * static_cast<double>(j + 1));
    EXPECT_DOUBLE_EQ(law.mrac_dr.mrac.nominal.damping_per_s, 31.0 + static_cast<double>(j));
    // The box moved with the model: the laws accept their initial gains.
    EXPECT_TRUE(control::validate(control::LawId::kMracDr, law).has_value()) << "joint " << j + 1;
    EXPECT_TRUE(control::validate(control::LawId::kMrac, law).has_value()) << "joint " << j + 1;
  }
  EXPECT_NE(text->find("# commissioned, stderr 10"), std::string::npos);
  EXPECT_NE(text->find("Table 1"), std::string::npos);  // the rest of the base is kept
}

TEST(CommissionOutputTest, StderrKeysAreWrittenUnderMracDrOnly) {
  auto text =
      commissioned_control_yaml(paper_yaml(), models(), references(), StderrKeys::kAsKeys, "test");
  ASSERT_TRUE(text.has_value());
  std::size_t count = 0;
  for (auto pos = text->find("nominal_gain_stderr_deg_s2_per_v: "); pos != std::string::npos;
       pos = text->find("nominal_gain_stderr_deg_s2_per_v: ", pos + 1)) {
    ++count;
  }
  EXPECT_EQ(count, 4U);
  EXPECT_NE(text->find("nominal_damping_stderr_per_s: 0.5"), std::string::npos);
}

TEST(CommissionOutputTest, AJointTheBaseDoesNotHaveIsAnError) {
  auto many = models();
  many.push_back(many.back());
  many.back().joint_id = 5;
  auto text =
      commissioned_control_yaml(paper_yaml(), many, references(), StderrKeys::kAsComments, "test");
  ASSERT_FALSE(text.has_value());
  EXPECT_NE(text.error().message.find("joint 5"), std::string::npos);
}

TEST(CommissionOutputTest, TheJsonHasTheIssuesFields) {
  const std::string json = commission_json(models());
  for (const char* key :
       {"\"joints\": [", "\"id\": 4", "\"gain_deg_s2_per_v\": 4000", "\"gain_stderr\": 40",
        "\"damping_per_s\": 34", "\"gravity_stiffness_per_s2\": 20",
        "\"coulomb_v\":", "\"dead_time_s\": 0.01", "\"excitation\": {\"voltage_limit_v\": 2"}) {
    EXPECT_NE(json.find(key), std::string::npos) << key;
  }
}

}  // namespace
}  // namespace mrac::commission
