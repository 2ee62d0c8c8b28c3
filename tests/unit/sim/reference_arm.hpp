#pragma once
// The reference arm of deploy/robots/arm4.yaml, for the sim tests and benchmark.
#include <cstdlib>
#include <iostream>
#include <string>

#include "mrac/config/arm_config.hpp"
#include "mrac/sim/arm_model.hpp"

namespace mrac::sim::testing {

inline const std::string kArmFile = std::string(MRAC_SOURCE_DIR) + "/deploy/robots/arm4.yaml";

inline ArmModel reference_arm_model() {
  auto model = config::load_arm_model_file(kArmFile);
  if (!model) {
    std::cerr << model.error().message << '\n';
    std::abort();
  }
  return *model;
}

}  // namespace mrac::sim::testing
