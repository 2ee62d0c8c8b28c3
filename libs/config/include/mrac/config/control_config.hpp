#pragma once
/// deploy/control/*.yaml -> the parameters of every control law for every joint.
/// Keys carry their units; gains are in the paper's degree units. Set-up code only.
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
};

/// Reads `voltage_limit_v`, `reference_model` and `joints` from `root`. Every value is range
/// checked, unknown keys are rejected, and each law's parameters pass control::validate();
/// errors name the file, the key path, the value and the allowed range.
Result<ControlConfig> load_control_config(const ConfigNode& root);
Result<ControlConfig> load_control_config_file(const std::string& path);

}  // namespace mrac::config
