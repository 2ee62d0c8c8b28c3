// Bad configuration and arguments (docs/operations.md): every service validates its YAML and CLI before it
// touches the bus. Each case makes a bad copy of a deployed file (so that the cases follow the
// real files), runs one service, and asserts a non-zero exit within a few seconds and a message
// that names the file, the key path, the bad value and the allowed range.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "process.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;

struct BadConfig {
  std::string name;
  std::string source;  ///< deployed file to copy, relative to the repository ("" = none)
  std::string find;    ///< first occurrence replaced in the copy
  std::string replace;
  std::vector<std::string> argv;     ///< service and arguments; "{file}" is the bad copy
  int exit_code;                     ///< 2: a bad file and a bad CLI value alike (bad input)
  std::vector<std::string> message;  ///< every one must appear in the output
};

void PrintTo(const BadConfig& c, std::ostream* os) { *os << c.name; }

class BadConfigTest : public ::testing::TestWithParam<BadConfig> {};

TEST_P(BadConfigTest, IsRefusedWithAMessageNamingFileKeyValueAndRange) {
  const BadConfig& c = GetParam();
  const std::string dir = scratch_dir("bad_config_" + c.name);
  std::string file;
  if (!c.source.empty()) {
    std::string text = read_file(std::string(MRAC_SOURCE_DIR) + "/" + c.source);
    const auto at = text.find(c.find);
    ASSERT_NE(at, std::string::npos) << c.source << " no longer contains '" << c.find << "'";
    text.replace(at, c.find.size(), c.replace);
    file = dir + "/" + c.name + ".yaml";
    std::ofstream(file) << text;
  }
  std::vector<std::string> argv = {bin_path(c.argv.front())};
  for (std::size_t i = 1; i < c.argv.size(); ++i) {
    argv.push_back(c.argv[i] == "{file}" ? file : c.argv[i]);
  }
  for (const char* common : {"--root", MRAC_SOURCE_DIR}) {
    argv.emplace_back(common);
  }
  if (c.argv.front() != "mrac-launch") {
    argv.insert(argv.end(), {"--domain", "231"});  // nothing else runs there
  }
  const auto start = std::chrono::steady_clock::now();
  const auto r = run(argv, 20s, dir + "/output.log");
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  std::printf("FAULT_MEASURE bad_config_%s refused_after %.3f ms\n", c.name.c_str(), ms);
  EXPECT_EQ(r.exit_code, c.exit_code) << r.output;
  EXPECT_LT(ms, 5000.0) << "validation must come before the bus";
  for (const auto& part : c.message) {
    EXPECT_NE(r.output.find(part == "{file}" ? file : part), std::string::npos)
        << "'" << part << "' missing from: " << r.output;
  }
}

// The ideal arm: the cases edit its text (the calibrated arm4.yaml has other values).
const std::string kRobot = "deploy/robots/arm4_ideal.yaml";
const std::string kControl = "deploy/control/paper.yaml";
const std::string kLaunch = "deploy/launch/sim.yaml";

INSTANTIATE_TEST_SUITE_P(
    Services, BadConfigTest,
    ::testing::Values(
        BadConfig{"robot_wrong_type",
                  kRobot,
                  "resistance_ohm: 1.16",
                  "resistance_ohm: abc",
                  {"mrac-arm-sim", "--robot", "{file}"},
                  2,
                  {"{file}", "arm.joints[0].resistance_ohm", "'abc'", "is not a number"}},
        BadConfig{"robot_duplicate_joint",
                  kRobot,
                  "    - id: 2  ",
                  "    - id: 1  ",
                  {"mrac-arm-sim", "--robot", "{file}"},
                  2,
                  {"{file}", "arm.joints[1].id", "duplicate id 1"}},
        BadConfig{"robot_negative_limit",
                  kRobot,
                  "command_limit_v: 5.0",
                  "command_limit_v: -5.0",
                  {"mrac-arm-sim", "--robot", "{file}"},
                  2,
                  {"{file}", "arm.command_limit_v", "-5.0", "out of range [0.1, 100]"}},
        BadConfig{
            "robot_negative_period",
            kRobot,
            "master_heartbeat_consumer_ms: 150",
            "master_heartbeat_consumer_ms: -150",
            {"mrac-gateway", "--robot", "{file}"},
            2,
            {"{file}", "drives.master_heartbeat_consumer_ms", "-150", "out of range [1, 65535]"}},
        BadConfig{"control_negative_gain",
                  kControl,
                  "gamma1: 5.0e-3",
                  "gamma1: -5.0e-3",
                  {"mrac-joint", "--joint", "1", "--law", "mrac", "--control", "{file}"},
                  2,
                  {"{file}", "joints[0].mrac.gamma1", "-5.0e-3", "out of range [0, 1000]"}},
        BadConfig{"control_out_of_range_frequency",
                  kControl,
                  "natural_frequency_rad_s: 16.5",
                  "natural_frequency_rad_s: 1e9",
                  {"mrac-joint", "--joint", "2", "--law", "mrac", "--control", "{file}"},
                  2,
                  {"{file}", "reference_model.natural_frequency_rad_s", "1e9",
                   "out of range [0.1, 1000]"}},
        BadConfig{"control_missing_key",
                  kControl,
                  "  - nominal_gain_deg_s2_per_v: 2386.4\n    ",
                  "  - ",
                  {"mrac-joint", "--joint", "1", "--law", "pid", "--control", "{file}"},
                  2,
                  {"{file}", "joints[0].nominal_gain_deg_s2_per_v", "missing required key"}},
        BadConfig{"control_unknown_key",
                  kControl,
                  "      gamma2: 1.0e-3",
                  "      gamma3: 1.0e-3",
                  {"mrac-joint", "--joint", "1", "--law", "mrac", "--control", "{file}"},
                  2,
                  {"{file}", "gamma3", "unknown key", "allowed: gamma1, gamma2"}},
        BadConfig{"launch_out_of_range_priority",
                  kLaunch,
                  "    priority: 40",  // the recorder's (a second priority: is a duplicate key)
                  "    priority: 120",
                  {"mrac-launch", "{file}"},
                  2,
                  {"{file}", "processes[0].priority", "120", "out of range [1, 99]"}},
        BadConfig{"launch_unknown_law",
                  "",
                  "",
                  "",
                  {"mrac-launch", MRAC_SOURCE_DIR "/deploy/launch/sim.yaml", "--law", "bogus"},
                  2,
                  {"--law", "'bogus'", "mrac, mrac_dr, pid, tde_ntsm"}},
        BadConfig{"launch_out_of_range_rate",
                  "",
                  "",
                  "",
                  {"mrac-launch", MRAC_SOURCE_DIR "/deploy/launch/sim.yaml", "--rate", "5"},
                  2,
                  {"--rate", "5", "[10, 2000] Hz"}},
        BadConfig{"joint_unknown_law",
                  "",
                  "",
                  "",
                  {"mrac-joint", "--joint", "1", "--law", "foo"},
                  2,
                  {"--law", "foo", "mrac,mrac_dr,pid,tde_ntsm"}},
        BadConfig{"joint_id_out_of_range",
                  "",
                  "",
                  "",
                  {"mrac-joint", "--joint", "7"},
                  2,
                  {"--joint", "7", "1 to 4"}},
        BadConfig{"gateway_negative_rate",
                  "",
                  "",
                  "",
                  {"mrac-gateway", "--rate", "-100"},
                  2,
                  {"--rate", "-100", "range"}},
        BadConfig{"supervisor_negative_following_error",
                  "",
                  "",
                  "",
                  {"mrac-supervisor", "--following-error-deg", "-3"},
                  2,
                  {"--following-error-deg", "-3", "range"}},
        BadConfig{"planner_negative_period",
                  "",
                  "",
                  "",
                  {"mrac-planner", "--trajectory", "sine:T=-1"},
                  2,
                  {"--trajectory", "sine:T=-1", "[0.1 s, inf]"}},
        BadConfig{"arm_sim_percent_out_of_range",
                  "",
                  "",
                  "",
                  {"mrac-arm-sim", "--drop-tpdo-percent", "150"},
                  2,
                  {"--drop-tpdo-percent", "150", "out of range [0, 100]"}}),
    [](const ::testing::TestParamInfo<BadConfig>& param_info) { return param_info.param.name; });

}  // namespace
}  // namespace mrac::test
