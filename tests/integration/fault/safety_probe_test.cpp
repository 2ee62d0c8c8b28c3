// A stop cannot be talked away (docs/safety.md, threats): spoofed SafetyState, strangers' and
// impostors' JointCommands, and restarts that must not forget a stop. Real processes on
// loopback; the bad samples come from fault_pub under a participant name of the test's choice.
#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <thread>

#include "fault_run.hpp"
#include "mrac/common/clock.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;

constexpr double kEnabled = 4.0;  // CiA 402 Operation enabled (JointState drive_state)

RunResult probe(const FaultRun& run, const std::string& fault_case, const std::string& name,
                double duration_s, double voltage_v = 4.9) {
  return run.tool("fault_pub",
                  {"--case", fault_case, "--joint", "2", "--duration-s", std::to_string(duration_s),
                   "--name", name, "--voltage", std::to_string(voltage_v)},
                  30s);
}

// The last value of `field` in rows received in [from, to], or NAN.
double last_in(const std::vector<Row>& rows, const std::string& field, double from_ns,
               double to_ns) {
  double value = NAN;
  for (const auto& r : rows) {
    if (r.at("receive_ns") >= from_ns && r.at("receive_ns") <= to_ns) {
      value = r.at(field);
    }
  }
  return value;
}

// The launcher started `process` a second time within 20 s (it was given restart: on-failure).
bool wait_for_restart(const FaultRun& run, const std::string& process) {
  const auto since = std::chrono::steady_clock::now();
  while (run.starts(process) < 2 && std::chrono::steady_clock::now() - since < 20s) {
    std::this_thread::sleep_for(10ms);
  }
  return run.starts(process) == 2;
}

// mrac-move --reset succeeded and RUNNING followed within 20 s.
testing::AssertionResult reset_and_wait_for_running(const FaultRun& run) {
  const auto reset_ns = realtime_ns();
  const auto reset = run.tool("mrac-move", {"--reset"}, 15s);
  if (reset.exit_code != 0) {
    return testing::AssertionFailure() << "mrac-move --reset failed: " << reset.output;
  }
  if (!run.wait_for_state(2, 20s, reset_ns)) {
    return testing::AssertionFailure() << "no RUNNING after the reset";
  }
  return testing::AssertionSuccess();
}

std::optional<Row> first_fault(const std::vector<Row>& safety, double from_ns) {
  return first_after(
      safety, from_ns, [](const Row& r) { return r.at("state") == 5.0; }, "stamp_ns");
}

TEST(SafetyProbe, ASpoofedRunningNeverLiftsALatchedStop) {
  FaultRun run({"probe_spoofed_running", {"--law", "mrac", "--duration", "120"}, 61});
  ASSERT_TRUE(run.wait_for_state(2, 60s));
  std::this_thread::sleep_for(2s);
  const auto stop = run.tool("mrac-move", {"--stop", "--category", "1"}, 15s);
  ASSERT_EQ(stop.exit_code, 0) << stop.output;
  // Latched either way: STOPPED, or FAULT when the loaded machine faulted the stop (a late
  // controller during the controlled stop, seen once in a full CI-like run).
  const auto stop_deadline = std::chrono::steady_clock::now() + 20s;
  bool latched = false;
  while (!latched && std::chrono::steady_clock::now() < stop_deadline) {
    latched = run.wait_for_state(4, 1s) || run.wait_for_state(5, 1s);
  }
  ASSERT_TRUE(latched) << "neither STOPPED nor FAULT after the stop";
  std::this_thread::sleep_for(1s);
  const auto from = static_cast<double>(realtime_ns());
  // A stranger, then a participant that claims the supervisor's name.
  EXPECT_EQ(probe(run, "safety_running", "probe", 2.0).exit_code, 0);
  EXPECT_EQ(probe(run, "safety_running", "mrac-supervisor", 2.0).exit_code, 0);
  const auto to = static_cast<double>(realtime_ns());
  std::this_thread::sleep_for(500ms);
  ASSERT_TRUE(run.finish().has_value());

  int enabled = 0;
  for (const auto& r : run.rows("JointState")) {
    if (r.at("receive_ns") >= from && r.at("receive_ns") <= to + 3e8 &&
        r.at("drive_state") == kEnabled) {
      ++enabled;
    }
  }
  report("probe_spoofed_running", "enabled_samples", enabled, "count");
  EXPECT_EQ(enabled, 0) << "a spoofed RUNNING re-enabled drives";
  const auto gateway = run.rows("GatewayStatus");
  EXPECT_GT(last_in(gateway, "foreign_safety_samples", from, to + 1e9), 10.0);
  EXPECT_EQ(last_in(gateway, "latched", from, to + 1e9), 1.0);
}

TEST(SafetyProbe, ASpoofedFaultIsAFaultTheSupervisorReportsToo) {
  FaultRun run({"probe_spoofed_fault", {"--law", "mrac", "--duration", "120"}, 62});
  ASSERT_TRUE(run.wait_for_state(2, 60s));
  std::this_thread::sleep_for(2s);
  const auto from = static_cast<double>(realtime_ns());
  EXPECT_EQ(probe(run, "safety_fault", "probe", 0.5).exit_code, 0);
  std::this_thread::sleep_for(1s);
  ASSERT_TRUE(run.finish().has_value());
  // The gateway stops and says why, and the supervisor's verdict agrees: never "RUNNING"
  // beside stopped drives.
  // The recorder keeps the spoofed samples too (counter from 1000001): the supervisor's own.
  std::vector<Row> supervisor;
  for (const auto& r : run.rows("SafetyState")) {
    if (r.at("counter") < 1e6) {
      supervisor.push_back(r);
    }
  }
  const auto fault = first_fault(supervisor, from);
  ASSERT_TRUE(fault) << "the supervisor never reported the gateway's stop";
  report_ms("probe_spoofed_fault", "supervisor_fault", (fault->at("stamp_ns") - from) * 1e-6);
  EXPECT_EQ(fault->at("reason_code"), 16.0);
}

TEST(SafetyProbe, AStrangersCommandsAreCountedAndNeverMoveOrStopTheArm) {
  FaultRun run({"probe_stranger_commands", {"--law", "mrac", "--duration", "120"}, 63});
  ASSERT_TRUE(run.wait_for_state(2, 60s));
  std::this_thread::sleep_for(2s);
  const auto from = static_cast<double>(realtime_ns());
  EXPECT_EQ(probe(run, "command_not_owner", "probe", 2.0, 4.9).exit_code, 0);
  EXPECT_EQ(probe(run, "command_nan", "probe", 1.0).exit_code, 0);
  const auto to = static_cast<double>(realtime_ns());
  std::this_thread::sleep_for(500ms);
  ASSERT_TRUE(run.finish().has_value());

  const auto fault = first_fault(run.rows("SafetyState"), from);
  EXPECT_FALSE(fault && fault->at("stamp_ns") < to + 3e8 &&
               !(fault->at("reason_code") >= 2.0 && fault->at("reason_code") <= 4.0))
      << "a stranger's command faulted the system, reason " << fault->at("reason_code");
  const auto gateway = run.rows("GatewayStatus");
  const double foreign = last_in(gateway, "drives_1_foreign_commands", from, to + 1e9);
  report("probe_stranger_commands", "foreign_commands", foreign, "count");
  EXPECT_GT(foreign, 100.0);
  double max_v = 0;
  for (const auto& r : of_joint(run.rows("JointState"), 2)) {
    if (r.at("receive_ns") >= from && r.at("receive_ns") <= to) {
      max_v = std::max(max_v, std::abs(r.at("applied_voltage_v")));
    }
  }
  report("probe_stranger_commands", "max_applied_voltage", max_v, "V");
  EXPECT_LT(max_v, 2.0) << "the stranger's 4.9 V reached the drive";
}

TEST(SafetyProbe, AnImpostorOfTheControllerIsASecondControllerFault) {
  FaultRun run({"probe_impostor", {"--law", "mrac", "--duration", "120"}, 64});
  ASSERT_TRUE(run.wait_for_state(2, 60s));
  std::this_thread::sleep_for(2s);
  const auto from = static_cast<double>(realtime_ns());
  EXPECT_EQ(probe(run, "command_not_owner", "mrac-joint-2", 1.0, 0.0).exit_code, 0);
  std::this_thread::sleep_for(500ms);
  ASSERT_TRUE(run.finish().has_value());
  const auto fault = first_fault(run.rows("SafetyState"), from);
  ASSERT_TRUE(fault) << "a second writer for joint 2 did not fault";
  report_ms("probe_impostor", "fault", (fault->at("stamp_ns") - from) * 1e-6);
  EXPECT_EQ(fault->at("reason_code"), 17.0);
  EXPECT_EQ(fault->at("offending_joint"), 2.0);
}

TEST(SafetyProbe, ARestartedSupervisorHoldsTheStopUntilAReset) {
  FaultRunOptions options{"probe_supervisor_restart", {"--law", "mrac", "--duration", "120"}, 65};
  options.restart = {"supervisor"};
  FaultRun run(options);
  ASSERT_TRUE(run.wait_for_state(2, 60s));
  std::this_thread::sleep_for(2s);
  const pid_t victim = run.pid("supervisor");
  ASSERT_GT(victim, 0);
  ASSERT_EQ(::kill(victim, SIGKILL), 0);
  ASSERT_TRUE(wait_for_restart(run, "supervisor")) << "the supervisor was not restarted";
  const auto restarted_ns = static_cast<double>(realtime_ns());
  ASSERT_TRUE(run.wait_for_state(4, 20s, static_cast<std::int64_t>(restarted_ns)))
      << "the restarted supervisor did not hold STOPPED";
  std::this_thread::sleep_for(3s);
  const auto reset_ns = static_cast<double>(realtime_ns());
  ASSERT_TRUE(reset_and_wait_for_running(run));
  std::this_thread::sleep_for(2s);
  ASSERT_TRUE(run.finish().has_value());

  bool stopped_seen = false;
  for (const auto& r : run.rows("SafetyState")) {
    if (r.at("stamp_ns") > restarted_ns && r.at("stamp_ns") < reset_ns) {
      EXPECT_NE(r.at("state"), 2.0) << "RUNNING before the reset";
      stopped_seen |= r.at("state") == 4.0 && r.at("reason_code") == 18.0;
    }
  }
  EXPECT_TRUE(stopped_seen) << "no STOPPED with reason 18 (supervisor restarted)";
  int enabled_late = 0;
  for (const auto& r : run.rows("JointState")) {
    if (r.at("receive_ns") > restarted_ns + 1e9 && r.at("receive_ns") < reset_ns &&
        r.at("drive_state") == kEnabled) {
      ++enabled_late;
    }
  }
  EXPECT_EQ(enabled_late, 0) << "drives enabled before the reset";
}

TEST(SafetyProbe, AfterAnArmSimulatorRestartAResetBringsTheDrivesBack) {
  FaultRunOptions options{"probe_arm_sim_restart", {"--law", "mrac", "--duration", "120"}, 66};
  options.restart = {"arm_sim"};
  FaultRun run(options);
  ASSERT_TRUE(run.wait_for_state(2, 60s));
  std::this_thread::sleep_for(2s);
  const pid_t victim = run.pid("arm_sim");
  ASSERT_GT(victim, 0);
  const auto kill_ns = static_cast<double>(realtime_ns());
  ASSERT_EQ(::kill(victim, SIGKILL), 0);
  ASSERT_TRUE(run.wait_for_state(5, 10s, static_cast<std::int64_t>(kill_ns)));
  ASSERT_TRUE(wait_for_restart(run, "arm_sim")) << "the arm simulator was not restarted";
  std::this_thread::sleep_for(3s);  // the gateway configures the booted drives again
  const auto reset_ns = static_cast<double>(realtime_ns());
  ASSERT_TRUE(reset_and_wait_for_running(run));
  std::this_thread::sleep_for(3s);
  ASSERT_TRUE(run.finish().has_value());
  int enabled = 0;
  for (const auto& r : run.rows("JointState")) {
    if (r.at("receive_ns") > reset_ns + 1.5e9 && r.at("drive_state") == kEnabled) {
      ++enabled;
    }
  }
  report("probe_arm_sim_restart", "enabled_after_reset", enabled, "samples");
  EXPECT_GT(enabled, 100) << "the drives were not enabled again after the reset";
  EXPECT_NE(run.log("gateway").find("configuring it again"), std::string::npos);
}

TEST(SafetyProbe, ADriveParameterChangedBehindTheGatewaysBackIsAFault) {
  FaultRunOptions options{"probe_parameter_change", {"--law", "mrac", "--duration", "120"}, 67};
  options.arm_sim_args = {"--tamper-at-s", "6", "--tamper-node", "3"};
  FaultRun run(options);
  ASSERT_TRUE(run.wait_for_state(2, 60s));
  ASSERT_TRUE(run.wait_for_state(5, 20s)) << "no FAULT after the 0x6007 change";
  std::this_thread::sleep_for(500ms);
  ASSERT_TRUE(run.finish().has_value());
  const auto tamper = run.log("arm_sim").find("sets drive 3's 0x6007 to 0");
  ASSERT_NE(tamper, std::string::npos) << "the simulator did not inject the change";
  const auto fault = first_fault(run.rows("SafetyState"), 0);
  ASSERT_TRUE(fault);
  EXPECT_EQ(fault->at("reason_code"), 13.0);
  EXPECT_EQ(fault->at("offending_joint"), 3.0);
  const auto line = run.log("arm_sim").rfind('\n', tamper);
  const auto tamper_ns = log_line_time_ns(run.log("arm_sim").substr(line + 1));
  ASSERT_TRUE(tamper_ns);
  const double ms = (fault->at("stamp_ns") - static_cast<double>(*tamper_ns)) * 1e-6;
  report_ms("probe_parameter_change", "fault_after_change", ms);
  // The stray SDO answer, or at the latest the next round of the audit (3.6 s).
  EXPECT_LE(ms, 4500.0);
}

TEST(SafetyProbe, AnRpdoTheGatewayDidNotSendIsAnotherMaster) {
  FaultRunOptions options{"probe_other_master", {"--law", "mrac", "--duration", "120"}, 68};
  options.arm_sim_args = {"--other-master-at-s", "6"};
  FaultRun run(options);
  ASSERT_TRUE(run.wait_for_state(2, 60s));
  ASSERT_TRUE(run.wait_for_state(5, 20s)) << "no FAULT after another master's RPDO";
  std::this_thread::sleep_for(500ms);
  ASSERT_TRUE(run.finish().has_value());
  const auto fault = first_fault(run.rows("SafetyState"), 0);
  ASSERT_TRUE(fault);
  EXPECT_EQ(fault->at("reason_code"), 14.0);
  EXPECT_NE(run.log("gateway").find("COB-ID 0x201"), std::string::npos) << run.log("gateway");
}

}  // namespace
}  // namespace mrac::test
