#pragma once
/// Loader for the `arm:` section of a robot file (deploy/robots/arm4.yaml, docs/arm.md).
/// Other top-level sections (`drives:`, `bus:`, ...) are ignored. Set-up code only.
#include <string>

#include "mrac/common/error.hpp"
#include "mrac/config/config_node.hpp"
#include "mrac/sim/arm_model.hpp"

namespace mrac::config {

/// Reads and validates `root.arm`: every key range-checked, unknown keys rejected, exactly
/// joints 1-4 and links 2-4, each once. Errors name the file and the key path.
Result<sim::ArmModel> load_arm_model(const ConfigNode& root);

/// The same, from a YAML file.
Result<sim::ArmModel> load_arm_model_file(const std::string& path);

}  // namespace mrac::config
