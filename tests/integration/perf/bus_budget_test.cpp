// The gateway's CAN bus budget check (docs/performance.md): with bus.bitrate_bps set it warns above 70 %
// load and refuses to start above 100 %; without a bitrate (CAN-ETH on loopback) nothing is
// checked. Runs the real mrac-gateway; the bring-up then fails fast (no drives answer).
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <string>

#include "process.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;

const std::string kGateway = std::string(MRAC_BIN_DIR) + "/mrac-gateway";

// arm4.yaml with its bus section changed: `mapping` and, when non-empty, `bitrate_bps`.
std::string robot_yaml(const std::string& dir, const std::string& mapping,
                       const std::string& bitrate_bps) {
  std::string text = read_file(std::string(MRAC_SOURCE_DIR) + "/deploy/robots/arm4.yaml");
  const auto replace = [&](const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) {
      text.replace(at, from.size(), to);
    }
  };
  replace("mapping: default", "mapping: " + mapping);
  if (!bitrate_bps.empty()) {
    replace("# bitrate_bps: 1000000", "bitrate_bps: " + bitrate_bps);
  }
  const std::string path = dir + "/robot_" + mapping + "_" + bitrate_bps + ".yaml";
  std::ofstream(path) << text;
  return path;
}

RunResult run_gateway(const std::string& robot, const std::string& rate_hz) {
  const std::string dir = robot.substr(0, robot.rfind('/'));
  const unsigned domain = test_domain_id(3);
  // Ports of this test process only: ctest runs the cases side by side.
  const unsigned port = 30000 + (static_cast<unsigned>(getpid()) % 5000) * 2;
  return run({kGateway, "--root", MRAC_SOURCE_DIR, "--domain", std::to_string(domain), "--robot",
              robot, "--rate", rate_hz, "--bus",
              "caneth:" + std::to_string(port) + "@127.0.0.1:" + std::to_string(port + 1),
              "--bring-up-timeout-s", "0.3", "--log-level", "info"},
             20s, dir + "/gateway_" + rate_hz + ".log");
}

class BusBudget : public ::testing::Test {
 protected:
  // A folder per case: the robot files and gateway logs of cases running side by side.
  std::string dir_ = scratch_dir(std::string("perf_bus_budget_") +
                                 ::testing::UnitTest::GetInstance()->current_test_info()->name());
};

TEST_F(BusBudget, DefaultMappingAt1kHzOn1MbitIsRefused) {
  const auto result = run_gateway(robot_yaml(dir_, "default", "1000000"), "1000");
  EXPECT_EQ(result.exit_code, 2);  // bad input: the robot file's bus at --rate
  EXPECT_NE(result.output.find("bus load of the default mapping at 1000"), std::string::npos)
      << result.output;
  EXPECT_NE(result.output.find(" is 143."), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("does not fit"), std::string::npos) << result.output;
  EXPECT_EQ(result.output.find("bringing up the drives"), std::string::npos) << result.output;
}

TEST_F(BusBudget, DefaultMappingAt500HzOn1MbitWarnsAndStarts) {
  const auto result = run_gateway(robot_yaml(dir_, "default", "1000000"), "500");
  EXPECT_NE(result.output.find("71.8 % of 1000000 bit/s (over 70 %)"), std::string::npos)
      << result.output;
  EXPECT_NE(result.output.find("bringing up the drives"), std::string::npos) << result.output;
}

TEST_F(BusBudget, PackedMappingAt1kHzOn1MbitWarnsAndStarts) {
  const auto result = run_gateway(robot_yaml(dir_, "packed", "1000000"), "1000");
  EXPECT_NE(result.output.find("73.0 % of 1000000 bit/s (over 70 %)"), std::string::npos)
      << result.output;
  EXPECT_NE(result.output.find("bringing up the drives"), std::string::npos) << result.output;
}

TEST_F(BusBudget, PackedMappingAt500HzIsWithinBudget) {
  const auto result = run_gateway(robot_yaml(dir_, "packed", "1000000"), "500");
  EXPECT_NE(result.output.find("bus load of the packed mapping at 500 Hz: 36.5 %"),
            std::string::npos)
      << result.output;
  EXPECT_EQ(result.output.find("over 70 %"), std::string::npos) << result.output;
}

TEST_F(BusBudget, PackedMappingAt1kHzOn500kbitIsRefused) {
  const auto result = run_gateway(robot_yaml(dir_, "packed", "500000"), "1000");
  EXPECT_EQ(result.exit_code, 2);  // bad input: the robot file's bus at --rate
  EXPECT_NE(result.output.find("does not fit"), std::string::npos) << result.output;
}

TEST_F(BusBudget, NoBitrateMeansNoCheck) {
  const auto result = run_gateway(robot_yaml(dir_, "default", ""), "1000");
  EXPECT_EQ(result.output.find("bus load"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("bringing up the drives"), std::string::npos) << result.output;
}

}  // namespace
}  // namespace mrac::test
