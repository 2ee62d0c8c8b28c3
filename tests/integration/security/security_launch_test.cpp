// mrac-launch --secure (docs/security.md): each DDS process gets its role's files, and a
// missing, expired or unverifiable file stops the launch before anything starts, named.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "process.hpp"
#include "security_pki.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

RunResult launch(const std::string& dir, std::vector<std::string> args) {
  std::vector<std::string> argv = {bin_path("mrac-launch"),
                                   std::string(MRAC_SOURCE_DIR) + "/deploy/launch/sim.yaml",
                                   "--dry-run", "--out", dir + "/run"};
  argv.insert(argv.end(), args.begin(), args.end());
  return run(argv, 60s, dir + "/launch.log");
}

TEST(SecurityLaunch, EveryDdsProcessGetsItsRoleAndTheArmSimulatorNone) {
  const std::string dir = scratch_dir("security_launch_roles");
  const std::string pki = security_pki();
  const auto plain = launch(dir, {"--secure", pki, "--protection", "ENCRYPT"});
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  for (const char* role :
       {"recorder", "supervisor", "gateway", "joint1", "joint2", "joint3", "joint4", "planner"}) {
    EXPECT_NE(plain.output.find("--security-role " + std::string(role) + " --protection ENCRYPT"),
              std::string::npos)
        << role << " in\n"
        << plain.output;
  }
  const auto arm_sim = plain.output.find("mrac-arm-sim");
  ASSERT_NE(arm_sim, std::string::npos);
  const auto line_end = plain.output.find('\n', arm_sim);
  EXPECT_EQ(plain.output.substr(arm_sim, line_end - arm_sim).find("--secure"), std::string::npos)
      << "the arm simulator has no DDS participant";
}

TEST(SecurityLaunch, AMissingExpiredOrForeignFileIsANamedError) {
  const std::string dir = scratch_dir("security_launch_errors");
  const std::string pki = security_pki();
  // A copy without joint3's key, one with joint2's expired certificate, one whose joint2
  // permissions are signed by another CA.
  const std::string broken = dir + "/pki";
  fs::copy(pki, broken, fs::copy_options::recursive | fs::copy_options::copy_symlinks);
  fs::remove(broken + "/roles/joint3/key.pem");
  auto missing = launch(dir, {"--secure", broken});
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_NE(missing.output.find("role joint3: " + broken + "/roles/joint3/key.pem is missing"),
            std::string::npos)
      << missing.output;

  fs::copy_file(pki + "/roles/joint3/key.pem", broken + "/roles/joint3/key.pem");
  fs::copy_file(pki + "/rogue/expired/roles/joint2/cert.pem", broken + "/roles/joint2/cert.pem",
                fs::copy_options::overwrite_existing);
  auto expired = launch(dir, {"--secure", broken});
  EXPECT_EQ(expired.exit_code, 2) << expired.output;
  EXPECT_NE(expired.output.find("role joint2: " + broken + "/roles/joint2/cert.pem has expired"),
            std::string::npos)
      << expired.output;

  fs::copy_file(pki + "/roles/joint2/cert.pem", broken + "/roles/joint2/cert.pem",
                fs::copy_options::overwrite_existing);
  fs::copy_file(pki + "/rogue/other_ca/roles/joint2/permissions.p7s",
                broken + "/roles/joint2/permissions.p7s", fs::copy_options::overwrite_existing);
  auto foreign = launch(dir, {"--secure", broken});
  EXPECT_EQ(foreign.exit_code, 2) << foreign.output;
  EXPECT_NE(foreign.output.find("role joint2: " + broken +
                                "/roles/joint2/permissions.p7s is not signed by"),
            std::string::npos)
      << foreign.output;
}

}  // namespace
}  // namespace mrac::test
