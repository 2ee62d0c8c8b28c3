#pragma once
/// The PKI of the security tests: deploy/security/make-pki --rogue into the build tree's
/// test-out/security_pki (kept between tests: make-pki keeps what still verifies).
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <string>

#include "process.hpp"

namespace mrac::test {

inline std::string security_pki() {
  const std::string dir = std::string(MRAC_BIN_DIR) + "/../test-out/security_pki";
  std::filesystem::create_directories(dir);
  const auto made =
      run({std::string(MRAC_SOURCE_DIR) + "/deploy/security/make-pki", dir, "--rogue"},
          std::chrono::seconds(120), dir + ".log");
  EXPECT_EQ(made.exit_code, 0) << made.output;
  return dir;
}

}  // namespace mrac::test
