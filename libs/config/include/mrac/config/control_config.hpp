#pragma once
/// deploy/control/*.yaml -> the parameters of every control law for every joint.
/// Keys carry their units; gains are in the paper's degree units. Set-up code only.
#include <cstdint>
#include <string>
#include <vector>

#include "mrac/common/error.hpp"
#include "mrac/config/config_node.hpp"
#include "mrac/control/joint_law.hpp"
#include "mrac/control/reference_model.hpp"

namespace mrac::config {

struct ControlConfig {
  control::ReferenceModelParams reference_model;  ///< shared by every joint (mrac's hold)
  double voltage_limit_v = control::kDefaultVoltageLimit_v;
  std::vector<control::LawParams> joints;  ///< joints[0] is joint 1
  std::string file;                        ///< where it was read from, for messages
};

/// Reads `voltage_limit_v`, `reference_model` and `joints` from `root`. Every value is range
/// checked, unknown keys are rejected, and each law's parameters pass control::validate();
/// errors name the file, the key path, the value and the allowed range.
Result<ControlConfig> load_control_config(const ConfigNode& root);
Result<ControlConfig> load_control_config_file(const std::string& path);

/// The parameters of joint `joint_id` (1 is the first); when the file lists fewer joints, an
/// error naming the file, e.g. "paper.yaml: joints: the file has 3 joints, joint 4 asked".
Result<control::LawParams> joint_params(const ControlConfig& config, std::int64_t joint_id);

}  // namespace mrac::config
