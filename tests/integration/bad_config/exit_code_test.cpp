// The exit-code table of docs/operations.md ("Exit codes", services/common exit_codes.hpp) for
// every executable: an unknown option and a missing or refused configuration file are bad input
// (2) with a message on stderr naming the option or the file; --help is 0. Each program runs
// with stdout and stderr apart, bounded in time, and is stopped by its PID if it overruns.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <string>
#include <vector>

#include "mrac/service/exit_codes.hpp"
#include "process.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;

struct Split {
  int exit_code = -1;  ///< -1: still running after the bound (then killed by its PID)
  std::string out;
  std::string err;
};

// Runs argv with stdout and stderr in two files of `dir`; SIGKILLs the PID after `bound`.
Split run_split(const std::vector<std::string>& argv, const std::string& dir,
                std::chrono::milliseconds bound = 20s) {
  const std::string out_path = dir + "/stdout.log";
  const std::string err_path = dir + "/stderr.log";
  Split result;
  {
    auto child = ChildProcess::start_split(argv, out_path, err_path);
    if (const auto code = child.wait_for(bound)) {
      result.exit_code = *code;
    }
  }  // a child still running after the bound is SIGKILLed by its PID here
  result.out = read_file(out_path);
  result.err = read_file(err_path);
  return result;
}

// Every executable, with what it needs before it reads its other options.
struct Program {
  std::string name;
  std::vector<std::string> required;  ///< arguments it requires
  bool dds = false;                   ///< takes --domain (nothing else runs on that domain)
};

const std::vector<Program> kPrograms = {
    {"mrac-arm-sim", {}},
    {"mrac-bench-loop", {}},
    {"mrac-calibrate", {}},
    {"mrac-commission", {"--in-process"}, true},
    {"mrac-experiment", {"--no-figures"}},
    {"mrac-gateway", {}, true},
    {"mrac-ipc-baseline", {}, true},
    {"mrac-joint", {"--joint", "1"}, true},
    {"mrac-launch", {std::string(MRAC_SOURCE_DIR) + "/deploy/launch/sim.yaml", "--dry-run"}},
    {"mrac-monitor", {"--once"}, true},
    {"mrac-move", {"--reset"}, true},
    {"mrac-planner", {}, true},
    {"mrac-record", {"--out", "/nonexistent-out"}, true},
    {"mrac-report", {"/nonexistent-run"}},
    {"mrac-ros2-bridge", {}, true},
    {"mrac-supervisor", {}, true},
    {"mrac-zn-tune", {}}};

std::string test_name(const ::testing::TestParamInfo<Program>& info) {
  std::string name = info.param.name;
  for (char& c : name) {
    c = c == '-' ? '_' : c;
  }
  return name;
}

void PrintTo(const Program& p, std::ostream* os) { *os << p.name; }

class ExitCode : public ::testing::TestWithParam<Program> {
 protected:
  Split run_program(const std::string& case_name, const std::vector<std::string>& extra) {
    const Program& p = GetParam();
    std::vector<std::string> argv = {bin_path(p.name)};
    argv.insert(argv.end(), p.required.begin(), p.required.end());
    argv.insert(argv.end(), extra.begin(), extra.end());
    if (p.dds) {
      argv.insert(argv.end(), {"--domain", std::to_string(test_domain_id(7))});
    }
    return run_split(argv, scratch_dir("exit_code_" + case_name + "_" + p.name));
  }
};

TEST_P(ExitCode, AnUnknownOptionIsBadInputNamingTheOptionOnStderr) {
  const auto r = run_program("unknown", {"--no-such-option-x"});
  EXPECT_EQ(r.exit_code, service::kExitBadInput) << r.err;
  EXPECT_NE(r.err.find("no-such-option-x"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(GetParam().name), std::string::npos)
      << "the program is not named: " << r.err;
}

TEST_P(ExitCode, HelpIsZeroAndListsVersion) {
  const auto r = run_program("help", {"--help"});
  EXPECT_EQ(r.exit_code, service::kExitOk) << r.err;
  EXPECT_NE(r.out.find("--version"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--help"), std::string::npos) << r.out;
}

// The configuration file each program reads itself, or (a program whose only file is the DDS
// profile) --dds-profile; "" for mrac-report, whose input is a recording (exit_code 1 below).
std::string config_option(const std::string& program) {
  if (program == "mrac-launch") return "";  // the launch file is the positional argument
  if (program == "mrac-bench-loop") return "--launch";
  if (program == "mrac-report") return "";
  if (program == "mrac-ipc-baseline" || program == "mrac-monitor" || program == "mrac-move" ||
      program == "mrac-record" || program == "mrac-ros2-bridge") {
    return "--dds-profile";
  }
  return "--robot";
}

// A missing file and a file that is not the YAML (or XML) it should be: bad input, the file named.
TEST_P(ExitCode, AMissingOrRefusedConfigurationFileIsBadInputNamingTheFile) {
  const Program& p = GetParam();
  if (p.name == "mrac-report") {
    // A missing recording is data, not configuration: a runtime failure (1), the folder named.
    const auto r = run_program("config_missing", {});
    EXPECT_EQ(r.exit_code, service::kExitFailure) << r.err;
    EXPECT_NE(r.err.find("/nonexistent-run"), std::string::npos) << r.err;
    return;
  }
  const std::string dir = scratch_dir("exit_code_config_" + p.name);
  const std::string refused = dir + "/refused.yaml";
  std::ofstream(refused) << "arm: [unclosed\n";
  const std::string option = config_option(p.name);
  for (const std::string& file : {std::string("/nonexistent/config.yaml"), refused}) {
    if ((option == "--dds-profile" || p.name == "mrac-bench-loop") && file == refused) {
      continue;  // read by Fast DDS, by mrac-launch: a failure after the start (1), not here
    }
    SCOPED_TRACE(file);
    auto args = option.empty() ? std::vector<std::string>{} : std::vector<std::string>{option};
    args.push_back(file);
    if (p.name == "mrac-launch") {
      // mrac-launch: the launch file replaces the deployed one (the first required argument).
      const auto r = run_split({bin_path(p.name), file, "--dry-run"}, dir);
      EXPECT_EQ(r.exit_code, service::kExitBadInput) << r.err;
      EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
      continue;
    }
    const auto r = run_program(file == refused ? "config_refused" : "config_missing", args);
    EXPECT_EQ(r.exit_code, service::kExitBadInput) << r.err;
    EXPECT_NE(r.err.find(file), std::string::npos) << "the file is not named on stderr: " << r.err;
  }
}

INSTANTIATE_TEST_SUITE_P(EveryExecutable, ExitCode, ::testing::ValuesIn(kPrograms), test_name);

// A --root without deploy/ is bad input in every program that takes one, the folder named.
TEST(ExitCodeRoot, ARootWithoutDeployIsBadInputInEveryProgram) {
  for (const Program& p : kPrograms) {
    if (p.name == "mrac-report") {
      continue;  // --root is for its figures only
    }
    SCOPED_TRACE(p.name);
    std::vector<std::string> argv = {bin_path(p.name)};
    argv.insert(argv.end(), p.required.begin(), p.required.end());
    argv.insert(argv.end(), {"--root", "/nonexistent-root"});
    if (p.dds) {
      argv.insert(argv.end(), {"--domain", std::to_string(test_domain_id(7))});
    }
    const auto r = run_split(argv, scratch_dir("exit_code_root_" + p.name));
    EXPECT_EQ(r.exit_code, service::kExitBadInput) << r.err;
    EXPECT_NE(r.err.find("/nonexistent-root"), std::string::npos) << r.err;
  }
}

}  // namespace
}  // namespace mrac::test
