#include "mrac/launch/launch_file.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

namespace mrac::launch {
namespace {

LaunchFile parse_ok(const std::string& text) {
  auto file = parse_launch_file(text, "test.yaml");
  EXPECT_TRUE(file.has_value()) << (file ? "" : file.error().message);
  return file ? *file : LaunchFile{};
}

std::string parse_error(const std::string& text) {
  auto file = parse_launch_file(text, "test.yaml");
  EXPECT_FALSE(file.has_value());
  return file ? "" : file.error().message;
}

TEST(LaunchFile, ParsesDefaultsAndProcesses) {
  const auto file = parse_ok(
      "defaults: {law: mrac, lockstep: false, note: }\n"
      "processes:\n"
      "  - name: joint2\n"
      "    exec: mrac-joint\n"
      "    args: [--joint, 2, --law, '${law}']\n"
      "    cpu: [1, 0]\n"
      "    priority: 70\n"
      "    restart: on-failure\n"
      "    max_restarts: 5\n"
      "    backoff_s: 0.25\n"
      "  - {name: planner, exec: /usr/bin/true, ends_run: true}\n");
  ASSERT_EQ(file.processes.size(), 2u);
  EXPECT_EQ(file.defaults.at("law"), "mrac");
  EXPECT_EQ(file.defaults.at("note"), "");
  const auto& joint = file.processes[0];
  EXPECT_EQ(joint.args, (std::vector<std::string>{"--joint", "2", "--law", "${law}"}));
  EXPECT_EQ(joint.cpus, (std::vector<int>{1, 0}));
  EXPECT_EQ(joint.priority, 70);
  EXPECT_EQ(joint.restart.mode, RestartMode::kOnFailure);
  EXPECT_EQ(joint.restart.max_restarts, 5);
  EXPECT_DOUBLE_EQ(joint.restart.backoff_s, 0.25);
  EXPECT_FALSE(joint.ends_run);
  EXPECT_EQ(file.processes[1].restart.mode, RestartMode::kNever);
  EXPECT_TRUE(file.processes[1].ends_run);
}

TEST(LaunchFile, ExpandsVariablesAndDropsEmptyArguments) {
  auto file = parse_ok(
      "defaults: {lockstep: false, rate_hz: 100}\n"
      "processes:\n"
      "  - {name: gw, exec: 'mrac-gateway', args: [--rate, '${rate_hz}', '${lockstep_flag}', "
      "x]}\n");
  Variables vars = file.defaults;
  derive_variables(vars);
  auto command = expand_command(file.processes[0], vars);
  ASSERT_TRUE(command.has_value()) << command.error().message;
  EXPECT_EQ(command->args, (std::vector<std::string>{"--rate", "100", "x"}));
  vars["lockstep"] = "true";
  derive_variables(vars);
  EXPECT_EQ(expand_command(file.processes[0], vars)->args,
            (std::vector<std::string>{"--rate", "100", "--lockstep", "x"}));
}

TEST(LaunchFile, UnknownVariableNamesProcessAndArgument) {
  auto file = parse_ok("processes:\n  - {name: a, exec: x, args: [ok, '${nope}']}\n");
  auto command = expand_command(file.processes[0], Variables{{"law", "pid"}});
  ASSERT_FALSE(command.has_value());
  EXPECT_EQ(command.error().message,
            "test.yaml: processes[0].args[1]: unknown variable 'nope' in '${nope}' (known: law)");
}

TEST(LaunchFile, BadFilesGiveClearErrors) {
  EXPECT_EQ(parse_error("defaults: {law: mrac}\n"), "test.yaml: processes: missing required list");
  EXPECT_EQ(parse_error("processes: []\n"), "test.yaml: processes: must list at least one process");
  EXPECT_EQ(parse_error("processes:\n  - {name: a, exec: x}\n  - {name: a, exec: y}\n"),
            "test.yaml: processes[1].name: 'a' is already used by another process");
  EXPECT_EQ(parse_error("processes:\n  - {name: a, exec: x, priority: 120}\n"),
            "test.yaml: processes[0].priority: 120 is out of range [1, 99]");
  EXPECT_EQ(parse_error("processes:\n  - {name: a, exec: x, restart: always}\n"),
            "test.yaml: processes[0].restart: 'always' is not one of: never, on-failure");
  EXPECT_EQ(parse_error("processes:\n  - {exec: x}\n"),
            "test.yaml: processes[0].name: missing required key");
  EXPECT_EQ(parse_error("processes:\n  - {name: 'a b', exec: x}\n"),
            "test.yaml: processes[0].name: 'a b' must use only letters, digits, '_', '-', '.'");
  EXPECT_EQ(parse_error("processes:\n  - {name: a, exec: x, cpu: [0.5]}\n"),
            "test.yaml: processes[0].cpu[0]: is not a whole CPU number");
  EXPECT_NE(parse_error("processes:\n  - {name: a, exec: x, arsg: [1]}\n")
                .find("processes[0].arsg: unknown key"),
            std::string::npos);
  EXPECT_NE(parse_error("process: []\n").find("process: unknown key"), std::string::npos);
  EXPECT_EQ(parse_error("defaults: {law: lqr}\nprocesses:\n  - {name: a, exec: x}\n"),
            "test.yaml: defaults.law: 'lqr' is not one of: mrac, mrac_dr, pid, tde_ntsm");
  EXPECT_EQ(
      parse_error("defaults: {trajectory: 'sine:T=-1'}\nprocesses:\n  - {name: a, exec: x}\n"),
      "test.yaml: defaults.trajectory: 'sine:T=-1': T=-1 is out of range (0, 3600] s");
  EXPECT_EQ(parse_error("defaults: {root: /tmp}\nprocesses:\n  - {name: a, exec: x}\n"),
            "test.yaml: defaults.root: is set by mrac-launch itself");
  EXPECT_NE(parse_error("processes:\n  - {name: a, exec: x, args: [[1]]}\n").find("args[0]"),
            std::string::npos);
}

TEST(LaunchFile, SecurityRoleIsReadCheckedAndGivenToTheStandby) {
  const auto file = parse_ok(
      "processes:\n"
      "  - {name: tool, exec: mrac-commission, security_role: commissioning}\n"
      "  - {name: j2, exec: mrac-joint, args: [--joint, 2], standby: true, security_role: "
      "joint2}\n"
      "  - {name: planner, exec: mrac-planner}\n");
  ASSERT_EQ(file.processes.size(), 4u);
  EXPECT_EQ(file.processes[0].security_role, "commissioning");
  EXPECT_EQ(file.processes[2].security_role, "");  // the launcher uses the name
  const auto backup = std::find_if(file.processes.begin(), file.processes.end(),
                                   [](const ProcessSpec& p) { return p.name == "j2-backup"; });
  ASSERT_NE(backup, file.processes.end());
  EXPECT_EQ(backup->security_role, "joint2_backup");
  EXPECT_NE(parse_error("processes:\n  - {name: a, exec: mrac-move, security_role: Bad-Role}\n")
                .find("security_role: 'Bad-Role' must use only a-z, 0-9 and '_'"),
            std::string::npos);
}

TEST(LaunchFile, MissingFileIsNamed) {
  auto file = load_launch_file("/nonexistent/sim.yaml");
  ASSERT_FALSE(file.has_value());
  EXPECT_NE(file.error().message.find("/nonexistent/sim.yaml: cannot open"), std::string::npos);
}

TEST(RestartPolicy, BackoffDoublesUpToTheCapAndStopsAtMax) {
  RestartPolicy policy{RestartMode::kOnFailure, 4, 0.5, 1.5};
  EXPECT_DOUBLE_EQ(restart_delay_s(policy, 0).value(), 0.5);
  EXPECT_DOUBLE_EQ(restart_delay_s(policy, 1).value(), 1.0);
  EXPECT_DOUBLE_EQ(restart_delay_s(policy, 2).value(), 1.5);
  EXPECT_DOUBLE_EQ(restart_delay_s(policy, 3).value(), 1.5);
  EXPECT_FALSE(restart_delay_s(policy, 4).has_value());
  policy.mode = RestartMode::kNever;
  EXPECT_FALSE(restart_delay_s(policy, 0).has_value());
}

// The shipped launch file: every process of the distributed system, with the agreed argv.
TEST(SimLaunchFile, ListsTheSystemWithTheAgreedArguments) {
  auto file = load_launch_file(std::string(MRAC_SOURCE_DIR) + "/deploy/launch/sim.yaml");
  ASSERT_TRUE(file.has_value()) << file.error().message;
  Variables vars = file->defaults;
  vars["root"] = "/repo";
  vars["bin"] = "/repo/build/bin";
  vars["lockstep"] = "true";
  derive_variables(vars);
  std::vector<std::string> names;
  for (const auto& p : file->processes) {
    names.push_back(p.name);
  }
  for (const char* name : {"arm_sim", "gateway", "joint1", "joint2", "joint3", "joint4", "planner",
                           "supervisor", "recorder"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
  }
  for (const auto& p : file->processes) {
    auto command = expand_command(p, vars);
    ASSERT_TRUE(command.has_value()) << command.error().message;
    const auto& a = command->args;
    const auto after = [&a](const std::string& flag) {
      const auto it = std::find(a.begin(), a.end(), flag);
      return it == a.end() || it + 1 == a.end() ? std::string("<none>") : *(it + 1);
    };
    EXPECT_EQ(after("--domain"), "0") << p.name;
    EXPECT_EQ(after("--root"), "/repo") << p.name;
    EXPECT_EQ(p.ends_run, p.name == "planner") << p.name;
    if (p.name.starts_with("joint")) {
      EXPECT_EQ(command->exec, "mrac-joint");
      EXPECT_EQ(after("--joint"), p.name.substr(5));
      EXPECT_EQ(after("--law"), "mrac");
      EXPECT_EQ(p.restart.mode, RestartMode::kOnFailure);
      EXPECT_NE(std::find(a.begin(), a.end(), "--lockstep"), a.end());
      EXPECT_EQ(after("--control"), "deploy/control/paper.yaml");
    }
    if (p.name == "gateway") {
      EXPECT_NE(std::find(a.begin(), a.end(), "--lockstep"), a.end());
      EXPECT_EQ(after("--bus"), "caneth:11899@127.0.0.1:11898");
    }
    if (p.name == "arm_sim") {
      EXPECT_EQ(after("--bus"), "caneth:11898@127.0.0.1:11899");
      EXPECT_EQ(after("--rate"), "100");
    }
    if (p.name == "planner") {
      EXPECT_EQ(after("--trajectory"), "sine:T=20");
      EXPECT_EQ(after("--duration-s"), "40");
    }
    if (p.name == "recorder") {
      EXPECT_EQ(after("--out"), "out/run/recording");
    }
  }
}

TEST(LaunchFile, AStandbyJointGetsABackupProcessAndTheGatewayFlag) {
  const auto file = parse_ok(
      "processes:\n"
      "  - {name: joint1, exec: mrac-joint, args: [--joint, 1]}\n"
      "  - {name: joint3, exec: mrac-joint, args: [--joint, 3, --law, mrac_dr], standby: true}\n"
      "  - {name: gateway, exec: mrac-gateway, args: ['${standby_flag}']}\n");
  ASSERT_EQ(file.processes.size(), 4u);
  const auto& backup = file.processes[3];
  EXPECT_EQ(backup.name, "joint3-backup");
  EXPECT_EQ(backup.args,
            (std::vector<std::string>{"--joint", "3", "--law", "mrac_dr", "--backup"}));
  EXPECT_EQ(file.standby_joints, (std::vector<int>{3}));
  Variables vars;
  derive_variables(vars, file.standby_joints);
  EXPECT_EQ(vars.at("standby_flag"), "--standby=3");
  derive_variables(vars, {1, 2, 3, 4});
  EXPECT_EQ(vars.at("standby_flag"), "--standby=1,2,3,4");
  derive_variables(vars);
  EXPECT_EQ(vars.at("standby_flag"), "");
}

TEST(LaunchFile, TwoControllersOfOneRoleForAJointAreRefused) {
  // Equal ownership strengths: DDS would pick one writer by GUID.
  EXPECT_NE(parse_error("processes:\n"
                        "  - {name: a, exec: mrac-joint, args: [--joint, 2]}\n"
                        "  - {name: b, exec: mrac-joint, args: [--joint, 2]}\n")
                .find("joint 2 already has a primary controller"),
            std::string::npos);
  EXPECT_NE(parse_error("processes:\n"
                        "  - {name: a, exec: mrac-joint, args: [--joint, 2], standby: true}\n"
                        "  - {name: b, exec: mrac-joint, args: [--joint, 2, --backup]}\n")
                .find("joint 2 already has a backup controller"),
            std::string::npos);
  EXPECT_NE(parse_error("processes:\n"
                        "  - {name: p, exec: mrac-planner, standby: true}\n")
                .find("only a joint controller"),
            std::string::npos);
  EXPECT_NE(parse_error("processes:\n"
                        "  - {name: j, exec: mrac-joint, args: [--law, pid], standby: true}\n")
                .find("needs '--joint N'"),
            std::string::npos);
}

TEST(LaunchFile, WarmStartKeysBecomeJointControllerOptions) {
  const auto file = parse_ok(
      "processes:\n"
      "  - name: joint2\n"
      "    exec: mrac-joint\n"
      "    args: [--joint, 2]\n"
      "    warm_start: '${out}/state/mrac-joint-2.yaml'\n"
      "    warm_start_fallback: cold\n"
      "    restart_args: [--warm-start, '${out}/state/mrac-joint-2-backup.yaml', --sync-s, 2]\n"
      "    standby: true\n");
  ASSERT_EQ(file.processes.size(), 2u);
  const std::vector<std::string> args{
      "--joint", "2", "--warm-start", "${out}/state/mrac-joint-2.yaml", "--warm-start-fallback",
      "cold"};
  EXPECT_EQ(file.processes[0].args, args);
  auto command = expand_command(file.processes[0], {{"out", "/r"}});
  ASSERT_TRUE(command.has_value()) << command.error().message;
  EXPECT_EQ(command->restart_args,
            (std::vector<std::string>{"--warm-start", "/r/state/mrac-joint-2-backup.yaml",
                                      "--sync-s", "2"}));
  EXPECT_EQ(command->args.back(), "cold");

  EXPECT_NE(parse_error("processes:\n"
                        "  - {name: p, exec: mrac-planner, warm_start: x.yaml}\n")
                .find("processes[0].warm_start: only a joint controller"),
            std::string::npos);
  EXPECT_NE(parse_error("processes:\n"
                        "  - {name: j, exec: mrac-joint, args: [--joint, 1], "
                        "warm_start: x.yaml, warm_start_fallback: warm}\n")
                .find("warm_start_fallback"),
            std::string::npos);
  EXPECT_NE(parse_error("processes:\n"
                        "  - {name: j, exec: mrac-joint, args: [--joint, 1], "
                        "warm_start_fallback: cold}\n")
                .find("needs warm_start"),
            std::string::npos);
}

}  // namespace
}  // namespace mrac::launch
