// One CLI convention for every executable (docs/operations.md "Exit codes"): `--version`
// prints the program and the build's git describe and exits 0; one rate range; old option
// spellings; --log-file. The exit codes of an unknown option, a bad configuration file and
// --help, for every executable, are exit_code_test's.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "process.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;

const std::vector<std::string> kPrograms = {
    "mrac-arm-sim",    "mrac-bench-loop", "mrac-calibrate",    "mrac-commission",
    "mrac-experiment", "mrac-gateway",    "mrac-ipc-baseline", "mrac-joint",
    "mrac-launch",     "mrac-monitor",    "mrac-move",         "mrac-planner",
    "mrac-record",     "mrac-report",     "mrac-supervisor",   "mrac-zn-tune"};

RunResult run_program(const std::string& program, const std::string& case_name,
                      const std::vector<std::string>& args) {
  std::vector<std::string> argv = {bin_path(program)};
  argv.insert(argv.end(), args.begin(), args.end());
  const std::string dir = scratch_dir("cli_" + case_name + "_" + program);
  return run(argv, 20s, dir + "/output.log");
}

class CliConvention : public ::testing::TestWithParam<std::string> {};

TEST_P(CliConvention, VersionPrintsTheProgramAndTheGitDescribe) {
  const auto r = run_program(GetParam(), "version", {"--version"});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const std::string prefix = GetParam() + " ";
  ASSERT_EQ(r.output.rfind(prefix, 0), 0U) << r.output;
  const std::string version = r.output.substr(prefix.size());
  EXPECT_NE(version.find_first_not_of(" \n"), std::string::npos) << "empty version";
  EXPECT_EQ(version.find("unknown"), std::string::npos) << r.output;
}

// What a program requires before it looks at the other options.
std::vector<std::string> required_args(const std::string& program) {
  if (program == "mrac-joint") return {"--joint", "1"};
  if (program == "mrac-launch") return {std::string(MRAC_SOURCE_DIR) + "/deploy/launch/sim.yaml"};
  if (program == "mrac-record") return {"--out", "/nonexistent-out"};
  if (program == "mrac-report") return {"/nonexistent-run"};
  return {};
}

std::string test_name(const ::testing::TestParamInfo<std::string>& info) {
  std::string name = info.param;
  for (char& c : name) {
    c = c == '-' ? '_' : c;
  }
  return name;
}

INSTANTIATE_TEST_SUITE_P(EveryExecutable, CliConvention, ::testing::ValuesIn(kPrograms), test_name);

// Every tool's --rate takes the same range (mrac/common/rates.hpp), named in the refusal.
class SameRateRange : public ::testing::TestWithParam<std::string> {};

TEST_P(SameRateRange, RefusesRatesOutsideTenToTwoThousandHz) {
  for (const std::string rate : {"9", "2001"}) {
    auto args = required_args(GetParam());
    args.insert(args.end(), {"--rate", rate});
    const auto r = run_program(GetParam(), "rate_" + rate, args);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("--rate"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("2000"), std::string::npos) << "the range is not named: " << r.output;
  }
}

INSTANTIATE_TEST_SUITE_P(EveryRateOption, SameRateRange,
                         ::testing::Values("mrac-arm-sim", "mrac-bench-loop", "mrac-commission",
                                           "mrac-gateway", "mrac-ipc-baseline", "mrac-joint",
                                           "mrac-launch", "mrac-planner", "mrac-report",
                                           "mrac-supervisor", "mrac-zn-tune"),
                         test_name);

// Durations carry their unit (--wait-s, --duration-s, ...); the old spellings still work for
// one release, hidden from --help.
TEST(CliConventionAliases, OldDurationSpellingsAreReadAsTheNewOnes) {
  const auto launch =
      run_program("mrac-launch", "alias",
                  {std::string(MRAC_SOURCE_DIR) + "/deploy/launch/sim.yaml", "--dry-run",
                   "--duration", "7", "--timeout", "9", "--stop-grace", "2"});
  EXPECT_EQ(launch.exit_code, 0) << launch.output;
  EXPECT_NE(launch.output.find("--duration-s 7"), std::string::npos) << launch.output;
  const auto move = run_program("mrac-move", "alias", {"--hold", "--wait", "nan"});
  EXPECT_EQ(move.exit_code, 2) << move.output;
  EXPECT_NE(move.output.find("--wait-s: 'nan' is not a finite number"), std::string::npos)
      << move.output;
  const auto help = run_program("mrac-move", "alias_help", {"--help"});
  EXPECT_NE(help.output.find("--wait-s"), std::string::npos) << help.output;
  EXPECT_EQ(help.output.find("--wait "), std::string::npos) << "the old spelling is listed";
}

// A bad --bus is a usage error in both programs that take one.
TEST(CliConventionBus, ABadBusUriIsAUsageErrorNamingTheUri) {
  for (const std::string program : {"mrac-gateway", "mrac-arm-sim"}) {
    const auto r = run_program(program, "bus", {"--bus", "caneth:nonsense"});
    EXPECT_EQ(r.exit_code, 2) << program << ": " << r.output;
    EXPECT_NE(r.output.find("--bus"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("caneth:nonsense"), std::string::npos) << r.output;
  }
}

// A runtime failure (the arguments are fine, the work fails) is exit 1.
TEST(CliConventionRuntime, AMissingRunFolderIsARuntimeFailure) {
  const auto r = run_program("mrac-report", "runtime", {"/nonexistent-run-folder"});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("/nonexistent-run-folder"), std::string::npos) << r.output;
}

// --log-file is one option with one meaning in every tool and service: what the program reports
// on stderr also goes to the file (tools copy their stderr; services log through spdlog). Each
// case fails before any DDS traffic (a missing recording: 1; a missing file or root: bad input,
// 2); its message must be in the file.
TEST(CliConventionLogFile, EveryToolAndServiceWritesItsMessagesToTheLogFile) {
  const std::string robot = "/nonexistent/robot.yaml";
  const std::vector<std::vector<std::string>> cases = {
      {"mrac-report", "/nonexistent-run-folder"},
      {"mrac-experiment", "--robot", robot},
      {"mrac-zn-tune", "--robot", robot},
      {"mrac-calibrate", "--root", "/nonexistent-root"},
      {"mrac-commission", "--in-process", "--robot", robot},
      {"mrac-move", "--reset", "--root", "/nonexistent-root"},
      {"mrac-monitor", "--once", "--root", "/nonexistent-root"},
      {"mrac-planner", "--robot", robot, "--domain", "231"},
      {"mrac-gateway", "--robot", robot, "--domain", "231"},
      {"mrac-bench-loop", "--launch", "/nonexistent/launch.yaml"}};
  for (const auto& command : cases) {
    const std::string& program = command[0];
    const std::string log_file = scratch_dir("cli_log_file_" + program) + "/logs/tool.log";
    std::vector<std::string> args(command.begin() + 1, command.end());
    args.insert(args.end(), {"--log-file", log_file});
    const auto r = run_program(program, "log_file", args);
    EXPECT_EQ(r.exit_code, program == "mrac-report" ? 1 : 2) << program << ": " << r.output;
    const std::string wanted = *std::find_if(command.begin(), command.end(), [](const auto& a) {
      return a.starts_with("/nonexistent");
    });
    EXPECT_NE(r.output.find(wanted), std::string::npos) << program << ": " << r.output;
    const std::string logged = read_file(log_file);
    EXPECT_NE(logged.find(wanted), std::string::npos) << program << ": " << log_file << " has:\n"
                                                      << logged;
  }
}

}  // namespace
}  // namespace mrac::test
