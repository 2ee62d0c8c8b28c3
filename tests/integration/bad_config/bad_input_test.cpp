// Input that used to crash, hang or lie (docs/safety.md), given to the real binaries:
// NaN and ±inf for every numeric option (a usage error, exit 2), a gains file with fewer
// joints than --joint asks for, and config files that are directories, FIFOs or hold complex
// or duplicate keys. Every case must end in time with its named message and no signal.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cctype>
#include <fstream>
#include <string>
#include <vector>

#include "process.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;

const std::string kSource = MRAC_SOURCE_DIR;
const std::string kRobot = kSource + "/deploy/robots/arm4.yaml";
const std::string kControl = kSource + "/deploy/control/paper.yaml";
const std::string kLaunch = kSource + "/deploy/launch/sim.yaml";

struct Outcome {
  int exit_code = -1;
  std::string output;
  double ms = 0.0;
};

// Runs `argv` (argv[0] from the bin folder) with a 20 s bound and prints a FAULT_MEASURE line.
Outcome run_case(const std::string& name, std::vector<std::string> argv) {
  const std::string dir = scratch_dir("bad_input_" + name);
  argv.front() = bin_path(argv.front());
  const auto start = std::chrono::steady_clock::now();
  const auto r = run(argv, 20s, dir + "/output.log");
  Outcome outcome{r.exit_code, r.output, 0.0};
  outcome.ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  std::printf("FAULT_MEASURE bad_input_%s refused_after %.3f ms\n", name.c_str(), outcome.ms);
  return outcome;
}

void expect_refused(const Outcome& r, int exit_code, const std::vector<std::string>& message) {
  EXPECT_EQ(r.exit_code, exit_code) << r.output;
  EXPECT_LT(r.ms, 5000.0) << "refusing must come before the bus";
  for (const auto& part : message) {
    EXPECT_NE(r.output.find(part), std::string::npos)
        << "'" << part << "' missing from: " << r.output;
  }
}

// ------------------------------------------------------------ numeric options: NaN and ±inf

struct NumericOption {
  std::string program;
  std::string option;
  std::vector<std::string> other_args;  ///< what the program needs to get to the option check
};

void PrintTo(const NumericOption& o, std::ostream* os) { *os << o.program << " " << o.option; }

class NonFiniteOptionTest : public ::testing::TestWithParam<NumericOption> {};

TEST_P(NonFiniteOptionTest, IsAUsageErrorNamingTheOption) {
  const NumericOption& o = GetParam();
  for (const std::string value : {"nan", "inf", "-inf", "NaN"}) {
    SCOPED_TRACE(o.program + " " + o.option + " " + value);
    std::vector<std::string> argv = {o.program};
    argv.insert(argv.end(), o.other_args.begin(), o.other_args.end());
    argv.push_back(o.option + "=" + value);  // "-inf" on its own would look like an option
    const std::string name = o.program + o.option + "_" + (value[0] == '-' ? "minus_inf" : value);
    expect_refused(run_case(name, argv), 2, {o.option, value + "' is not a finite number"});
  }
}

const std::vector<std::string> kDomain = {"--domain", "231"};  // nothing else runs there

std::vector<NumericOption> options_of(const std::string& program,
                                      const std::vector<std::string>& options,
                                      const std::vector<std::string>& other_args = kDomain) {
  std::vector<NumericOption> out;
  for (const auto& option : options) {
    out.push_back({program, option, other_args});
  }
  return out;
}

std::vector<NumericOption> all_numeric_options() {
  std::vector<std::vector<NumericOption>> tables = {
      options_of("mrac-gateway",
                 {"--rate", "--budget", "--lockstep-timeout-s", "--safety-timeout-s",
                  "--stop-timeout-s", "--bring-up-timeout-s"}),
      options_of("mrac-joint", {"--rate", "--max-sample-age-s"},
                 {"--joint", "1", "--domain", "231"}),
      options_of("mrac-planner", {"--rate", "--duration", "--velocity-limit-deg-s",
                                  "--acceleration-limit-deg-s2", "--jerk-limit-deg-s3"}),
      options_of("mrac-supervisor", {"--rate", "--following-error-deg", "--silence-ms",
                                     "--saturation-s", "--stop-timeout-s"}),
      options_of("mrac-arm-sim",
                 {"--rate", "--timeout", "--stats-interval-s", "--drop-tpdo-percent", "--emcy-at-s",
                  "--stop-after-s", "--tx-drop-percent", "--tx-corrupt-percent",
                  "--tx-wrong-dlc-percent", "--tx-unknown-id-percent", "--tx-duplicate-percent",
                  "--tx-delay-percent", "--tx-delay-ms"}),
      options_of("mrac-zn-tune", {"--rate", "--step-deg"}, {}),
      options_of("mrac-report", {"--rate", "--duration", "--window-start-s", "--period-s"},
                 {"/nonexistent-run"}),
      options_of("mrac-record", {"--flush-interval"},
                 {"--out", "/nonexistent-out", "--domain", "231"}),
      options_of("mrac-monitor", {"--discovery-timeout", "--refresh-hz"}),
      options_of("mrac-ipc-baseline", {"--rate"}),
      options_of("mrac-launch", {"--duration", "--rate", "--timeout", "--stop-grace"}, {kLaunch}),
      options_of("mrac-move", {"--wait"}, {"--hold", "--domain", "231"}),
      options_of("mrac-move", {"--speed"}, {"--goal", "0,0,0,0", "--domain", "231"}),
      options_of("mrac-move", {"--duration"}, {"--sine", "T=20", "--domain", "231"}),
      options_of("mrac-bench-loop", {"--duration", "--baseline-s", "--warmup-s"}, {}),
      // test tools (fault_pub is not listed yet)
      options_of("dds_peer", {"--rate-hz", "--timeout-s"}, {"--role", "pub", "--domain", "231"}),
      options_of("tools_topic_pub", {"--rate-hz", "--position-deg"}),
      options_of("arm_sim_client", {"--volts", "--timeout-s"}, {"--bus", "caneth:1@127.0.0.1:2"}),
  };
  std::vector<NumericOption> all;
  for (const auto& table : tables) {
    all.insert(all.end(), table.begin(), table.end());
  }
  return all;
}

std::string test_name(const ::testing::TestParamInfo<NumericOption>& param_info) {
  std::string name = param_info.param.program + param_info.param.option;
  for (char& c : name) {
    c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  }
  return name;
}

INSTANTIATE_TEST_SUITE_P(EveryExecutable, NonFiniteOptionTest,
                         ::testing::ValuesIn(all_numeric_options()), test_name);

// ------------------------------------------------------- a gains file with fewer joints

// paper.yaml without its joint 4.
std::string three_joint_gains(const std::string& dir) {
  std::string text = read_file(kControl);
  const auto joint4 = text.find(
      "  # -------------------------------------------------------------"
      "--- joint 4");
  EXPECT_NE(joint4, std::string::npos) << kControl << " no longer marks joint 4";
  text.resize(joint4);
  const std::string file = dir + "/three_joints.yaml";
  std::ofstream(file) << text;
  return file;
}

TEST(FewerJointsThanAsked, JointControllerNamesTheFileAndTheJoint) {
  const std::string file = three_joint_gains(scratch_dir("bad_input_three_joints"));
  for (const std::string law : {"pid", "tde_ntsm", "mrac", "mrac_dr"}) {
    SCOPED_TRACE(law);
    const auto r = run_case("three_joints_" + law, {"mrac-joint", "--joint", "4", "--law", law,
                                                    "--control", file, "--domain", "231"});
    expect_refused(r, 2, {file + ": joints: the file has 3 joints, joint 4 asked"});
  }
}

TEST(FewerJointsThanAsked, JointThreeOfThreeStillLoads) {
  // The check must not be off by one: joint 3 exists, so the controller gets past the
  // gains and waits for DDS peers; it is stopped by PID at the bound (no refusal message).
  const std::string file = three_joint_gains(scratch_dir("bad_input_joint3_of_3"));
  const std::string dir = scratch_dir("bad_input_joint3_of_3_run");
  const auto r = run({bin_path("mrac-joint"), "--joint", "3", "--law", "pid", "--control", file,
                      "--domain", "231"},
                     3s, dir + "/output.log");
  EXPECT_EQ(r.output.find("joint 3 asked"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("running pid"), std::string::npos) << r.output;
}

// ------------------------------------------------ config files that are not plain YAML maps

struct ConfigUser {
  std::string name;
  std::vector<std::string> argv;  ///< "{file}" stands for the bad config
  int exit_code;                  ///< 2 in every program: bad input (docs/operations.md)
};

void PrintTo(const ConfigUser& c, std::ostream* os) { *os << c.name; }

class BadConfigFileTest : public ::testing::TestWithParam<ConfigUser> {
 protected:
  void refuse(const std::string& kind, const std::string& file,
              const std::vector<std::string>& message) {
    const ConfigUser& c = GetParam();
    std::vector<std::string> argv;
    for (const auto& arg : c.argv) {
      argv.push_back(arg == "{file}" ? file : arg);
    }
    const auto r = run_case(c.name + "_" + kind, argv);
    SCOPED_TRACE(kind);
    expect_refused(r, c.exit_code, message);
    EXPECT_EQ(r.output.find("terminate called"), std::string::npos) << r.output;
  }
};

TEST_P(BadConfigFileTest, DirectoryIsRefused) {
  const std::string dir = scratch_dir("bad_input_dir_" + GetParam().name);
  refuse("directory", dir, {dir + ": is a directory, not a regular file"});
}

TEST_P(BadConfigFileTest, FifoIsRefusedWithoutBlocking) {
  const std::string fifo = scratch_dir("bad_input_fifo_" + GetParam().name) + "/config.yaml";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  refuse("fifo", fifo, {fifo + ": is a FIFO, not a regular file"});
}

TEST_P(BadConfigFileTest, ComplexKeyIsRefused) {
  const std::string file = scratch_dir("bad_input_complex_" + GetParam().name) + "/config.yaml";
  std::ofstream(file) << "? [a, b]\n: 1\n";
  refuse("complex_key", file, {file + ": <top>: line 1: a key must be a plain name"});
}

TEST_P(BadConfigFileTest, DuplicateSectionIsRefused) {
  // The deployed file with its first section repeated at the end: yaml-cpp would keep the
  // first silently.
  const std::string file = scratch_dir("bad_input_dup_" + GetParam().name) + "/config.yaml";
  const bool launch = GetParam().argv.front() == "mrac-launch";
  const bool control = GetParam().name.find("control") != std::string::npos;
  const std::string source = launch ? kLaunch : control ? kControl : kRobot;
  const std::string section = launch ? "processes" : control ? "voltage_limit_v" : "arm";
  std::string text = read_file(source);
  const auto at = text.find("\n" + section + ":");
  ASSERT_NE(at, std::string::npos) << source << " has no top-level " << section;
  text += "\n" + text.substr(at + 1, text.find('\n', at + 1) - at) + "\n";
  std::ofstream(file) << text;
  refuse("duplicate_section", file, {file + ": " + section + ": duplicate key (line "});
}

INSTANTIATE_TEST_SUITE_P(
    EveryConfigUser, BadConfigFileTest,
    ::testing::Values(
        ConfigUser{"gateway_robot", {"mrac-gateway", "--robot", "{file}", "--domain", "231"}, 2},
        ConfigUser{"joint_robot",
                   {"mrac-joint", "--joint", "1", "--robot", "{file}", "--domain", "231"},
                   2},
        ConfigUser{"joint_control",
                   {"mrac-joint", "--joint", "1", "--control", "{file}", "--domain", "231"},
                   2},
        ConfigUser{"planner_robot", {"mrac-planner", "--robot", "{file}", "--domain", "231"}, 2},
        ConfigUser{
            "supervisor_robot", {"mrac-supervisor", "--robot", "{file}", "--domain", "231"}, 2},
        ConfigUser{"arm_sim_robot", {"mrac-arm-sim", "--robot", "{file}"}, 2},
        ConfigUser{"experiment_robot", {"mrac-experiment", "--robot", "{file}"}, 2},
        ConfigUser{"experiment_control", {"mrac-experiment", "--control", "{file}"}, 2},
        ConfigUser{"zn_tune_robot", {"mrac-zn-tune", "--robot", "{file}"}, 2},
        ConfigUser{"commission_robot", {"mrac-commission", "--in-process", "--robot", "{file}"}, 2},
        ConfigUser{"commission_control",
                   {"mrac-commission", "--in-process", "--control", "{file}", "--out", "/dev/null"},
                   2},
        ConfigUser{"launch_file", {"mrac-launch", "{file}", "--dry-run"}, 2}),
    [](const ::testing::TestParamInfo<ConfigUser>& param_info) { return param_info.param.name; });

}  // namespace
}  // namespace mrac::test
