#pragma once
/// Loader for the `drives:` and `bus:` sections of a robot YAML (deploy/robots/arm4.yaml).
/// Set-up code only.
#include "mrac/common/error.hpp"
#include "mrac/config/config_node.hpp"
#include "mrac/drive/drive_params.hpp"

namespace mrac::config {

struct DriveConfig {
  drive::DriveParams drives;
  drive::BusParams bus;
};

/// Reads `drives:` and `bus:` from the root of a robot YAML; other sections are not looked at.
/// Both sections and all their keys are optional, with the defaults of drive_params.hpp.
/// Present keys are range-checked, unknown keys are rejected, and the heartbeat timeouts must
/// exceed the heartbeat periods they watch. Errors name the file, key, value and range.
Result<DriveConfig> load_drive_config(const ConfigNode& root);

}  // namespace mrac::config
