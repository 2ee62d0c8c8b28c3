// mrac-launch with stand-in children (tools_standin): argv, logs, restarts, stops by PID,
// failures named, bad launch files and overrides.
#include <gtest/gtest.h>

#include <csignal>
#include <string>

#include "capture.hpp"
#include "process.hpp"
#include "tools_support.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;

const std::string kLaunch = kBin + "/mrac-launch";

struct Run {
  std::string dir;
  std::string out;
  std::string yaml;
};

Run prepare(const std::string& name, const std::string& yaml_text) {
  Run run;
  run.dir = fresh_dir("tools_launch_" + name);
  run.out = run.dir + "/out";
  run.yaml = run.dir + "/launch.yaml";
  write_text(run.yaml, yaml_text);
  return run;
}

ChildProcess start_launcher(const Run& run, std::vector<std::string> extra = {}) {
  std::vector<std::string> argv{kLaunch, run.yaml, "--out", run.out};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return ChildProcess::start(argv, run.dir + "/launcher.stderr");
}

std::string log_of(const Run& run, const std::string& process) {
  return read_file(run.out + "/logs/" + process + ".log");
}

TEST(Launcher, StartsEveryChildWithItsArgvAndCompletesWhenTheEndsRunChildExits) {
  const auto run = prepare("argv",
                           "defaults: {law: mrac, lockstep: false, tag: a}\n"
                           "processes:\n"
                           "  - name: worker\n"
                           "    exec: tools_standin\n"
                           "    args: [--joint, 2, --law, '${law}', '${lockstep_flag}', "
                           "'tag=${tag}', '${out}/x']\n"
                           "  - {name: finisher, exec: tools_standin, args: [--exit-after, 1.0],"
                           " ends_run: true}\n");
  auto launcher = start_launcher(run, {"--law", "pid", "--set", "tag=b"});

  const auto code = launcher.wait_for(20s);

  ASSERT_TRUE(code.has_value()) << read_file(run.dir + "/launcher.stderr");
  EXPECT_EQ(*code, 0) << read_file(run.dir + "/launcher.stderr");
  const std::string worker = log_of(run, "worker");
  EXPECT_TRUE(contains(worker, "argv=--joint 2 --law pid tag=b " + run.out + "/x\n")) << worker;
  EXPECT_TRUE(contains(worker, "standin got signal 15")) << worker;  // stopped by SIGTERM
  const auto pids = standin_pids(run.out + "/logs/worker.log");
  ASSERT_EQ(pids.size(), 1u);
  EXPECT_TRUE(process_gone(pids[0]));
  const std::string launch_log = read_file(run.out + "/logs/launch.log");
  EXPECT_TRUE(contains(launch_log, "complete: finisher exited 0")) << launch_log;
  const std::string summary = read_file(run.out + "/launch_summary.json");
  EXPECT_TRUE(contains(summary, "\"pids\": [" + std::to_string(pids[0]) + "]")) << summary;
  EXPECT_TRUE(contains(summary, "\"failed\": []")) << summary;
  EXPECT_TRUE(contains(summary, "\"exit_code\": 0")) << summary;
}

TEST(Launcher, RestartsAnOnFailureChildAfterSigkillWithoutTouchingTheOthers) {
  const auto run = prepare("restart",
                           "processes:\n"
                           "  - {name: flaky, exec: tools_standin, args: [--joint, 3],"
                           " restart: on-failure, max_restarts: 2, backoff_s: 0.2}\n"
                           "  - {name: steady, exec: tools_standin}\n");
  auto launcher = start_launcher(run);
  ASSERT_TRUE(wait_until(
      [&] {
        return standin_pids(run.out + "/logs/flaky.log").size() == 1 &&
               standin_pids(run.out + "/logs/steady.log").size() == 1;
      },
      10s));
  const pid_t first = standin_pids(run.out + "/logs/flaky.log")[0];
  const pid_t steady = standin_pids(run.out + "/logs/steady.log")[0];

  ::kill(first, SIGKILL);

  ASSERT_TRUE(
      wait_until([&] { return standin_pids(run.out + "/logs/flaky.log").size() == 2; }, 10s))
      << read_file(run.out + "/logs/launch.log");
  const pid_t second = standin_pids(run.out + "/logs/flaky.log")[1];
  EXPECT_NE(second, first);
  EXPECT_TRUE(contains(log_of(run, "flaky"), "start 2, pid " + std::to_string(second)));
  EXPECT_TRUE(contains(log_of(run, "flaky"), "argv=--joint 3"));
  EXPECT_EQ(standin_pids(run.out + "/logs/steady.log").size(), 1u);
  EXPECT_FALSE(process_gone(steady));
  launcher.signal(SIGTERM);
  const auto code = launcher.wait_for(20s);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 1);  // flaky failed once, even though its restart ran fine
  const std::string stderr_text = read_file(run.dir + "/launcher.stderr");
  EXPECT_TRUE(
      contains(stderr_text, "failed: flaky (killed by signal 9 (SIGKILL); restarted 1 time)"))
      << stderr_text;
  EXPECT_TRUE(process_gone(second));
  EXPECT_TRUE(process_gone(steady));
  const std::string summary = read_file(run.out + "/launch_summary.json");
  EXPECT_TRUE(contains(summary, "\"restarts\": 1")) << summary;
  EXPECT_TRUE(contains(summary, "\"exit_codes\": [137, 0]")) << summary;
}

TEST(Launcher, ForwardsSigtermAndStopsEveryChildByPid) {
  const auto run = prepare("sigterm",
                           "processes:\n"
                           "  - {name: a, exec: tools_standin}\n"
                           "  - {name: b, exec: tools_standin}\n");
  auto launcher = start_launcher(run);
  ASSERT_TRUE(wait_until(
      [&] {
        return standin_pids(run.out + "/logs/a.log").size() == 1 &&
               standin_pids(run.out + "/logs/b.log").size() == 1;
      },
      10s));

  launcher.signal(SIGTERM);
  const auto code = launcher.wait_for(15s);

  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0) << read_file(run.dir + "/launcher.stderr");
  for (const char* name : {"a", "b"}) {
    EXPECT_TRUE(contains(log_of(run, name), "standin got signal 15")) << name;
    EXPECT_TRUE(process_gone(standin_pids(run.out + "/logs/" + name + ".log")[0])) << name;
  }
  EXPECT_TRUE(contains(read_file(run.out + "/launch_summary.json"), "\"during_stop\": true"));
}

TEST(Launcher, ForwardsSigintAsSigint) {
  const auto run = prepare("sigint", "processes:\n  - {name: a, exec: tools_standin}\n");
  auto launcher = start_launcher(run);
  ASSERT_TRUE(wait_until([&] { return standin_pids(run.out + "/logs/a.log").size() == 1; }, 10s));

  launcher.signal(SIGINT);

  ASSERT_EQ(launcher.wait_for(15s).value_or(-1), 0);
  EXPECT_TRUE(contains(log_of(run, "a"), "standin got signal 2"));
}

TEST(Launcher, SigkillsAChildThatIgnoresSigtermAndNamesIt) {
  const auto run = prepare("stubborn",
                           "processes:\n"
                           "  - {name: stubborn, exec: tools_standin, args: [--ignore-term]}\n"
                           "  - {name: finisher, exec: tools_standin, args: [--exit-after, 0.5],"
                           " ends_run: true}\n");
  auto launcher = start_launcher(run, {"--stop-grace", "0.5"});

  const auto code = launcher.wait_for(20s);

  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 1);
  const std::string stderr_text = read_file(run.dir + "/launcher.stderr");
  EXPECT_TRUE(contains(stderr_text, "failed: stubborn (did not stop within 0.5")) << stderr_text;
  EXPECT_TRUE(process_gone(standin_pids(run.out + "/logs/stubborn.log")[0]));
}

TEST(Launcher, KeepsTheOthersRunningAndExitsNonZeroNamingAFailedChild) {
  const auto run = prepare("failed",
                           "processes:\n"
                           "  - {name: crasher, exec: tools_standin,"
                           " args: [--exit-after, 0.2, --exit-code, 3]}\n"
                           "  - {name: finisher, exec: tools_standin, args: [--exit-after, 1.5],"
                           " ends_run: true}\n");
  auto launcher = start_launcher(run);

  const auto code = launcher.wait_for(20s);

  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 1);
  const std::string stderr_text = read_file(run.dir + "/launcher.stderr");
  EXPECT_TRUE(contains(stderr_text, "failed: crasher (exit code 3)")) << stderr_text;
  EXPECT_TRUE(contains(stderr_text, "complete: finisher exited 0")) << stderr_text;
  EXPECT_TRUE(contains(log_of(run, "finisher"), "standin exits 0"));
  EXPECT_TRUE(contains(read_file(run.out + "/launch_summary.json"), "\"failed\": [\"crasher\"]"));
}

TEST(Launcher, WallClockBoundStopsTheRunWithExitCode3) {
  const auto run = prepare("timeout", "processes:\n  - {name: sleeper, exec: tools_standin}\n");
  auto launcher = start_launcher(run, {"--timeout", "1"});

  const auto code = launcher.wait_for(15s);

  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 3);
  EXPECT_TRUE(contains(read_file(run.dir + "/launcher.stderr"), "wall-clock bound of 1"));
  EXPECT_TRUE(contains(log_of(run, "sleeper"), "standin got signal 15"));
}

TEST(Launcher, AppliesAffinityAndWarnsWhenTheOsRefusesIt) {
  const auto run = prepare("affinity",
                           "processes:\n"
                           "  - {name: pinned, exec: tools_standin, cpu: [0]}\n"
                           "  - {name: refused, exec: tools_standin, cpu: [1000],"
                           " args: [--exit-after, 0.5], ends_run: true}\n");
  auto launcher = start_launcher(run);

  const auto code = launcher.wait_for(20s);

  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0) << read_file(run.dir + "/launcher.stderr");
  EXPECT_TRUE(contains(log_of(run, "pinned"), "standin affinity=0 "));
  const std::string launch_log = read_file(run.out + "/logs/launch.log");
  EXPECT_TRUE(contains(launch_log, "refused: CPU affinity refused (Invalid argument)"))
      << launch_log;
  EXPECT_TRUE(contains(log_of(run, "refused"), "CPU affinity refused"));
}

TEST(Launcher, NoRtIgnoresAffinity) {
  const auto run = prepare("no_rt",
                           "processes:\n"
                           "  - {name: refused, exec: tools_standin, cpu: [1000], priority: 10,"
                           " args: [--exit-after, 0.3], ends_run: true}\n");
  auto launcher = start_launcher(run, {"--no-rt"});

  ASSERT_EQ(launcher.wait_for(20s).value_or(-1), 0);
  EXPECT_FALSE(contains(read_file(run.out + "/logs/launch.log"), "affinity refused"));
  EXPECT_TRUE(contains(log_of(run, "refused"), "policy=other"));
}

TEST(Launcher, AppliesSchedFifoOrWarnsThatItWasRefused) {
  const auto run = prepare("fifo",
                           "processes:\n"
                           "  - {name: fifo, exec: tools_standin, priority: 10,"
                           " args: [--exit-after, 0.3], ends_run: true}\n");
  auto launcher = start_launcher(run);

  ASSERT_EQ(launcher.wait_for(20s).value_or(-1), 0);
  const bool applied = contains(log_of(run, "fifo"), "policy=fifo");
  const bool warned =
      contains(read_file(run.out + "/logs/launch.log"), "SCHED_FIFO priority 10 refused");
  EXPECT_TRUE(applied != warned) << log_of(run, "fifo");  // one or the other, never silent
}

struct BadCase {
  const char* yaml;
  const char* message;
};

TEST(Launcher, BadLaunchFilesExit2WithTheFileKeyAndValue) {
  const BadCase cases[] = {
      {"processes:\n  - {name: a, exec: tools_standin, prio: 3}\n",
       "launch.yaml: processes[0].prio: unknown key"},
      {"processes:\n  - {name: a, exec: tools_standin}\n  - {name: a, exec: tools_standin}\n",
       "launch.yaml: processes[1].name: 'a' is already used by another process"},
      {"processes:\n  - {name: a, exec: tools_standin, priority: 0}\n",
       "launch.yaml: processes[0].priority: 0 is out of range [1, 99]"},
      {"processes:\n  - {name: a, exec: tools_standin, args: ['${nope}']}\n",
       "launch.yaml: processes[0].args[0]: unknown variable 'nope'"},
      {"processes:\n  - {name: a, exec: no_such_tool}\n",
       "launch.yaml: processes[0].exec: '" MRAC_BIN_DIR "/no_such_tool' does not exist"},
      {"defaults: {rate_hz: -5}\nprocesses:\n  - {name: a, exec: tools_standin}\n",
       "launch.yaml: defaults.rate_hz: -5 is out of range [10, 2000] Hz"},
      {"processes: {name: a}\n", "launch.yaml: processes: must be a list"},
      {"processes: [\n", "launch.yaml: invalid YAML"},
  };
  for (const auto& c : cases) {
    const auto run = prepare("bad_file", c.yaml);
    const auto result =
        mrac::test::run({kLaunch, run.yaml, "--out", run.out}, 20s, run.dir + "/launcher.stderr");
    EXPECT_EQ(result.exit_code, 2) << c.yaml << result.output;
    EXPECT_TRUE(contains(result.output, c.message)) << c.yaml << "\n" << result.output;
  }
}

TEST(Launcher, BadOverridesExit2NamingTheOptionValueAndRange) {
  const auto run = prepare("bad_override",
                           "defaults: {law: mrac, trajectory: 'sine:T=20', duration_s: 40}\n"
                           "processes:\n  - {name: a, exec: tools_standin}\n");
  const std::pair<std::vector<std::string>, std::string> cases[] = {
      {{"--trajectory", "sine:T=-1"},
       "--trajectory: 'sine:T=-1': T=-1 is out of range (0, 3600] s"},
      {{"--trajectory", "square"}, "--trajectory: 'square' is not 'hold' or"},
      {{"--law", "lqr"}, "--law: 'lqr' is not one of: mrac, mrac_dr, pid, tde_ntsm"},
      {{"--rate", "0"}, "--rate: 0 is out of range [10, 2000] Hz"},
      {{"--duration-s", "abc"}, "--duration-s: 'abc' is not a number"},
      {{"--duration", "abc"}, "--duration-s: 'abc' is not a number"},  // the old spelling
      {{"--domain", "999"}, "--domain: 999 is out of range [0, 232]"},
      {{"--set", "nope=1"}, "--set: 'nope' is not a variable of"},
      {{"--set", "law"}, "--set: 'law' is not NAME=VALUE"},
      {{"--timeout-s", "-1"}, "--timeout-s: -1 is out of range [0, 86400] s"},
  };
  for (const auto& [args, message] : cases) {
    std::vector<std::string> argv{kLaunch, run.yaml, "--out", run.out};
    argv.insert(argv.end(), args.begin(), args.end());
    const auto result = mrac::test::run(argv, 20s, run.dir + "/launcher.stderr");
    EXPECT_EQ(result.exit_code, 2) << args[0] << result.output;
    EXPECT_TRUE(contains(result.output, message)) << message << "\n" << result.output;
  }
  EXPECT_FALSE(std::filesystem::exists(run.out + "/logs"));  // nothing was started
}

TEST(Launcher, DryRunShowsTheShippedSystemWithOverrides) {
  const std::string dir = fresh_dir("tools_launch_dry_run");
  const auto result = mrac::test::run(
      {kLaunch, std::string(MRAC_SOURCE_DIR) + "/deploy/launch/sim.yaml", "--dry-run", "--lockstep",
       "--law", "tde_ntsm", "--rate", "500", "--out", dir + "/out"},
      20s, dir + "/launcher.stderr");
  EXPECT_EQ(result.exit_code, 0) << result.output;
  EXPECT_TRUE(contains(result.output, "--joint 3 --law tde_ntsm --rate 500")) << result.output;
  EXPECT_TRUE(contains(result.output, "--rate 500 --lockstep --lockstep-observer mrac-record "
                                      "--bus caneth:11899@127.0.0.1:11898"))
      << result.output;
  EXPECT_TRUE(contains(result.output, "--out " + dir + "/out/recording")) << result.output;
  EXPECT_FALSE(contains(result.output, "--bus-log")) << "bus_log is off by default";
  EXPECT_EQ(occurrences(result.output, "--dds-profile deploy/dds/loopback.xml"), 8U)
      << "every DDS process but the arm simulator: " << result.output;
}

// The launch keys dds_profile (one profile for the whole system) and bus_log.
TEST(Launcher, DryRunShowsTheDdsProfileAndBusLogKeys) {
  const std::string dir = fresh_dir("tools_launch_dry_run_keys");
  const auto result = mrac::test::run(
      {kLaunch, std::string(MRAC_SOURCE_DIR) + "/deploy/launch/sim.yaml", "--dry-run", "--set",
       "dds_profile=deploy/dds/interop.xml", "--set", "bus_log=true", "--out", dir + "/out"},
      20s, dir + "/launcher.stderr");
  EXPECT_EQ(result.exit_code, 0) << result.output;
  EXPECT_EQ(occurrences(result.output, "--dds-profile deploy/dds/interop.xml"), 8U)
      << result.output;
  EXPECT_TRUE(contains(result.output, "--bus-log " + dir + "/out/bus_gateway.log"))
      << result.output;
  EXPECT_TRUE(contains(result.output, "--bus-log " + dir + "/out/bus_arm_sim.log"))
      << result.output;
}

}  // namespace
}  // namespace mrac::test
