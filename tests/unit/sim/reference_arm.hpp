#pragma once
// The arms of deploy/robots/ for the sim tests and benchmark: arm4.yaml (calibrated to the
// paper's lab arm) and arm4_ideal.yaml (rigid, noise-free: the maths checks use it).
#include <cstdlib>
#include <iostream>
#include <string>

#include "mrac/config/arm_config.hpp"
#include "mrac/sim/arm_model.hpp"

namespace mrac::sim::testing {

inline const std::string kArmFile = std::string(MRAC_SOURCE_DIR) + "/deploy/robots/arm4.yaml";
inline const std::string kIdealArmFile =
    std::string(MRAC_SOURCE_DIR) + "/deploy/robots/arm4_ideal.yaml";

inline ArmModel load_or_abort(const std::string& file) {
  auto model = config::load_arm_model_file(file);
  if (!model) {
    std::cerr << model.error().message << '\n';
    std::abort();
  }
  return *model;
}

inline ArmModel ideal_arm_model() { return load_or_abort(kIdealArmFile); }
inline ArmModel calibrated_arm_model() { return load_or_abort(kArmFile); }
/// The arm the maths checks run on: the ideal one (docs/arm.md).
inline ArmModel reference_arm_model() { return ideal_arm_model(); }

}  // namespace mrac::sim::testing
