// Processes that die or hang mid-motion (docs/safety.md): SIGKILL and SIGSTOP of a joint controller,
// the gateway, the planner, the supervisor and the arm simulator, at 100 Hz and at 1 kHz. Each
// test measures detection and reaction times from the recording and the arm simulator's log,
// prints them as FAULT_MEASURE lines and asserts bounds of at least 5x the expected time.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <memory>
#include <regex>
#include <sstream>
#include <thread>

#include "fault_run.hpp"
#include "mrac/common/clock.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;
constexpr double kDegPerRad = 57.29577951308232;
constexpr int kFault = 5;
constexpr int kRunning = 2;
constexpr int kQuickStopActive = 5;

bool disabled(const Row& r) {
  const int s = static_cast<int>(r.at("drive_state"));
  return s == 1 || s == 2;  // Switch on disabled, Ready to switch on: power off, brake engaged
}

double ms_between(double from_ns, double to_ns) { return (to_ns - from_ns) * 1e-6; }

// The first FAULT SafetyState stamped after `from_ns`.
std::optional<Row> first_fault(const std::vector<Row>& safety, double from_ns) {
  return first_after(
      safety, from_ns, [](const Row& r) { return static_cast<int>(r.at("state")) == kFault; },
      "stamp_ns");
}

// Per joint: the time every drive was disabled after `from_ns`, and how far the joint moved
// from its position at `from_ns` until then.
struct StopOutcome {
  double disabled_ms = NAN;
  double moved_deg = 0.0;
};
StopOutcome stop_outcome(const std::vector<Row>& joint_states, double from_ns) {
  StopOutcome out;
  double start = NAN;
  for (const auto& r : joint_states) {
    if (r.at("receive_ns") < from_ns) {
      start = r.at("position_rad");
      continue;
    }
    if (std::isnan(start)) {
      start = r.at("position_rad");
    }
    out.moved_deg = std::max(out.moved_deg, std::abs(r.at("position_rad") - start) * kDegPerRad);
    if (disabled(r)) {
      out.disabled_ms = ms_between(from_ns, r.at("receive_ns"));
      break;
    }
  }
  return out;
}

// The SafetyState the supervisor published last before `at_ns` (-1 when none).
int safety_state_at(const std::vector<Row>& safety, double at_ns) {
  int state = -1;
  for (const auto& r : safety) {
    if (r.at("stamp_ns") < at_ns) {
      state = static_cast<int>(r.at("state"));
    }
  }
  return state;
}

// A kill only shows its own reaction when the arm was RUNNING at that moment. On this shared
// 2-core machine an overload can fault the run before (gateway or controller silent): then the
// case did not happen, and the test is skipped with the reason instead of measuring another
// fault. Empty when the arm was RUNNING.
std::string not_running_at(const FaultRun& run, double at_ns) {
  const int state = safety_state_at(run.rows("SafetyState"), at_ns);
  return state == kRunning ? std::string()
                           : "the supervisor was in state " + std::to_string(state) +
                                 " (not RUNNING) when the fault was injected: machine overloaded";
}

// True when every joint's last JointState before `at_ns` was Operation enabled.
bool all_enabled_at(const std::vector<Row>& states, double at_ns) {
  for (int j = 1; j <= 4; ++j) {
    double last = -1;
    for (const auto& r : of_joint(states, j)) {
      if (r.at("receive_ns") < at_ns) {
        last = r.at("drive_state");
      }
    }
    if (last != 4.0) {
      return false;
    }
  }
  return true;
}

// One run with `victim` SIGKILLed 3 s into RUNNING. A kill only shows its own reaction when the
// arm was RUNNING at that moment (and, with `require_all_enabled`, every drive enabled). On
// this shared 2-core VM a stall of more than 3 cycles can fault the run before (measured at
// 1 kHz: a 38 ms stall of the SCHED_FIFO gateway); such a run shows nothing about the kill, so
// it is repeated, up to 3 runs, and only then the test is skipped with the reason.
struct KilledRun {
  std::unique_ptr<FaultRun> run;
  double kill_ns = 0;
  std::string skip;     ///< non-empty: no run reached the kill in RUNNING
  std::string failure;  ///< non-empty: the run itself did not work
};
KilledRun kill_mid_motion(FaultRunOptions options, const std::string& victim,
                          bool require_all_enabled) {
  KilledRun out;
  const unsigned salt = options.salt;
  for (int attempt = 1; attempt <= 3; ++attempt) {
    // A new DDS domain and new ports per run: 17 keeps the domains apart (FaultRun maps the
    // salt to a domain modulo 100). A step of 50 gave run 3 run 1's domain, and once in CI that
    // run 3 never reached RUNNING; the suspect, not proven, is what run 1's SIGKILLed process
    // left on that domain.
    options.salt = salt + 17U * static_cast<unsigned>(attempt - 1);
    out.run = std::make_unique<FaultRun>(options);
    FaultRun& run = *out.run;
    if (!run.wait_for_state(kRunning, 60s)) {
      out.failure = "never RUNNING: " + read_file(run.out() + "/logs/launch.log");
      return out;
    }
    std::this_thread::sleep_for(3s);  // mid-motion on the sinusoid
    const pid_t pid = run.pid(victim);
    if (pid <= 0 || ::kill(pid, SIGKILL) != 0) {
      out.failure = "no process " + victim + " to kill";
      return out;
    }
    out.kill_ns = static_cast<double>(realtime_ns());
    std::this_thread::sleep_for(3s);
    if (!run.finish().has_value()) {
      out.failure = "the launcher did not stop";
      return out;
    }
    out.skip = not_running_at(run, out.kill_ns);
    if (out.skip.empty() && require_all_enabled &&
        !all_enabled_at(run.rows("JointState"), out.kill_ns)) {
      out.skip = "late commands had quick-stopped a drive before the kill: no mid-motion case";
    }
    if (out.skip.empty()) {
      return out;
    }
    std::printf("%s: run %d not usable (%s)\n", options.name.c_str(), attempt, out.skip.c_str());
    out.skip = "3 runs, none usable; the last: " + out.skip;
  }
  return out;
}

// "Nothing lost" up to the fault. At 100 Hz it holds. At 1 kHz this 2-core VM loses bursts of
// 5-12 consecutive JointState cycles in the first second of motion — for every reader, the
// controllers too (no command answers them), so the loss is in the best-effort transport, not
// in the recorder — and the late-command policy counts them. There the gaps are reported, not
// asserted (docs/safety.md).
void expect_nothing_lost(const std::string& fault_case, int rate_hz, const std::string& gaps) {
  report(fault_case, "recording_gap_runs",
         static_cast<double>(std::count(gaps.begin(), gaps.end(), ';')), "count");
  if (rate_hz <= 100) {
    EXPECT_EQ(gaps, "") << "nothing lost up to the fault";
  } else if (!gaps.empty()) {
    std::printf("%s: samples missing from the recording: %s\n", fault_case.c_str(), gaps.c_str());
  }
}

void kill_joint_controller_mid_motion(int rate_hz, unsigned salt) {
  const std::string name = "fault_kill_joint_" + std::to_string(rate_hz) + "hz";
  const double period_ms = 1000.0 / rate_hz;
  auto killed = kill_mid_motion(
      FaultRunOptions{
          name, {"--law", "mrac", "--duration", "60", "--rate", std::to_string(rate_hz)}, salt},
      "joint2", rate_hz > 100);
  ASSERT_TRUE(killed.failure.empty()) << killed.failure;
  if (!killed.skip.empty()) {
    GTEST_SKIP() << killed.skip;
  }
  FaultRun& run = *killed.run;
  const double kill_ns = killed.kill_ns;

  // The killed writer's last command.
  const auto commands = of_joint(run.rows("JointCommand"), 2);
  double victim_writer = NAN;
  double last_seq = 0;
  for (const auto& r : commands) {
    if (r.at("receive_ns") < kill_ns) {
      victim_writer = r.at("writer_id");
    }
  }
  for (const auto& r : commands) {
    if (r.at("writer_id") == victim_writer) {
      last_seq = std::max(last_seq, r.at("seq"));
    }
  }
  ASSERT_GT(last_seq, 0.0);
  const auto states = run.rows("JointState");
  ASSERT_TRUE(all_enabled_at(states, kill_ns)) << "the arm was not in motion at the kill";
  const auto joint2 = of_joint(states, 2);
  // Gateway: 3 cycles with the previous command, then a quick stop (seen one cycle later).
  // Quick stop active, or Switch on disabled already when the ramp ended within the cycle.
  const auto quick = first_after(
      joint2, kill_ns, [](const Row& r) { return static_cast<int>(r.at("drive_state")) != 4; });
  ASSERT_TRUE(quick.has_value()) << "joint 2 never left Operation enabled";
  const int quick_state = static_cast<int>(quick->at("drive_state"));
  EXPECT_TRUE(quick_state == kQuickStopActive || quick_state == 1) << quick_state;
  const double reaction_cycles = quick->at("seq") - last_seq;
  report(name, "gateway_quick_stop_after_last_command", reaction_cycles, "cycles");
  report_ms(name, "gateway_quick_stop_seen", ms_between(kill_ns, quick->at("receive_ns")));
  EXPECT_LE(reaction_cycles, 3 + 2) << "3 substituted commands, the quick stop, its TPDO";
  // At 1 kHz the victim's last commands may have come after their cycle's deadline: recorded,
  // but already late for the gateway, which then held 3 cycles from an earlier one.
  if (rate_hz <= 100) {
    EXPECT_GE(reaction_cycles, 3 + 1) << "the late-command policy holds 3 cycles first";
  }
  const auto gw = run.rows("GatewayStatus");
  ASSERT_FALSE(gw.empty());
  const double substituted = gw.back().at("drives_1_substituted_commands");
  report(name, "joint2_substituted_commands", substituted, "count");
  EXPECT_GE(substituted, 3.0);

  // Supervisor: FAULT, reason 3, joint 2.
  const auto fault = first_fault(run.rows("SafetyState"), kill_ns);
  ASSERT_TRUE(fault.has_value());
  expect_nothing_lost(name, rate_hz, recording_gaps(run, kill_ns, fault->at("stamp_ns")));
  const double fault_ms = ms_between(kill_ns, fault->at("stamp_ns"));
  report_ms(name, "supervisor_fault", fault_ms);
  EXPECT_EQ(static_cast<int>(fault->at("reason_code")), 3);
  EXPECT_EQ(static_cast<int>(fault->at("offending_joint")), 2);
  EXPECT_LE(fault_ms, 5 * std::max(10 * period_ms, 50.0) + 500.0);

  // A controlled stop: every drive disabled, the others held until then.
  for (int j = 1; j <= 4; ++j) {
    const auto outcome = stop_outcome(of_joint(states, j), kill_ns);
    const std::string joint = "joint" + std::to_string(j);
    ASSERT_FALSE(std::isnan(outcome.disabled_ms)) << joint << " was never disabled";
    report_ms(name, joint + "_disabled", outcome.disabled_ms);
    report(name, joint + "_moved_until_disabled", outcome.moved_deg, "deg");
    EXPECT_LE(outcome.disabled_ms, 5 * 1000.0) << joint;  // stop timeout 0.8 s + ramp
    // Joint 2's quick stop jerks the others through the arm's coupling (measured up to 4.4 deg
    // on joint 4 under MRAC at 100 Hz); a controlled stop keeps it within a few degrees.
    EXPECT_LE(outcome.moved_deg, 8.0) << joint;
  }
}

TEST(ProcessFault, JointControllerSigkillAt100HzIsDetectedWithinThreeCyclesAndStopsTheArm) {
  kill_joint_controller_mid_motion(100, 1);
}

TEST(ProcessFault, JointControllerSigkillAt1kHzIsDetectedWithinThreeCyclesAndStopsTheArm) {
  kill_joint_controller_mid_motion(1000, 2);
}

void kill_gateway_mid_motion(int rate_hz, unsigned salt) {
  const std::string name = "fault_kill_gateway_" + std::to_string(rate_hz) + "hz";
  const double period_ms = 1000.0 / rate_hz;
  auto killed = kill_mid_motion(
      FaultRunOptions{
          name, {"--law", "mrac", "--duration", "60", "--rate", std::to_string(rate_hz)}, salt},
      "gateway", false);
  ASSERT_TRUE(killed.failure.empty()) << killed.failure;
  if (!killed.skip.empty()) {
    GTEST_SKIP() << killed.skip;
  }
  FaultRun& run = *killed.run;
  const double kill_ns = killed.kill_ns;

  // The drives' heartbeat consumer (150 ms) trips; 0x6007 = quick stop.
  std::array<double, 4> reaction_ms{NAN, NAN, NAN, NAN};
  // The first state change of each drive that carries the consumer's EMCY (0x8130): Quick stop
  // active, or Switch on disabled when the ramp ended before the next log check (at 1 kHz).
  const std::regex change(
      "drive ([1-4]): NMT [a-z-]+, [A-Za-z ]+, statusword 0x[0-9A-F]+, "
      "last EMCY 0x8130");
  std::istringstream log(run.log("arm_sim"));
  for (std::string line; std::getline(log, line);) {
    const auto t = log_line_time_ns(line);
    std::smatch m;
    if (!t || static_cast<double>(*t) < kill_ns - 1e6 || !std::regex_search(line, m, change)) {
      continue;
    }
    auto& ms = reaction_ms[static_cast<std::size_t>(std::stoi(m[1]) - 1)];
    if (std::isnan(ms)) {
      ms = ms_between(kill_ns, static_cast<double>(*t));
    }
  }
  const double expected_ms = 150.0 + period_ms;
  for (int j = 0; j < 4; ++j) {
    const double ms = reaction_ms[static_cast<std::size_t>(j)];
    ASSERT_FALSE(std::isnan(ms)) << "drive " << j + 1 << " never applied its 0x6007 reaction";
    report_ms(name, "drive" + std::to_string(j + 1) + "_quick_stop", ms);
    EXPECT_LE(ms, 5 * expected_ms) << "drive " << j + 1;
  }
  const auto fault = first_fault(run.rows("SafetyState"), kill_ns);
  ASSERT_TRUE(fault.has_value());
  expect_nothing_lost(name, rate_hz, recording_gaps(run, kill_ns, fault->at("stamp_ns")));
  report_ms(name, "supervisor_fault", ms_between(kill_ns, fault->at("stamp_ns")));
  EXPECT_EQ(static_cast<int>(fault->at("reason_code")), 2);
}

TEST(ProcessFault, GatewaySigkillTripsEveryDrivesHeartbeatConsumerWithinItsTimePlusOneCycle) {
  kill_gateway_mid_motion(100, 3);
}

TEST(ProcessFault, GatewaySigkillAt1kHzTripsEveryDrivesHeartbeatConsumer) {
  kill_gateway_mid_motion(1000, 4);
}

TEST(ProcessFault, PlannerSigkillHoldsTheLastSetpointAndTheSupervisorStops) {
  const std::string name = "fault_kill_planner";
  auto killed = kill_mid_motion(
      FaultRunOptions{name, {"--law", "mrac", "--duration", "60", "--rate", "100"}, 5, false},
      "planner", false);
  ASSERT_TRUE(killed.failure.empty()) << killed.failure;
  if (!killed.skip.empty()) {
    GTEST_SKIP() << killed.skip;
  }
  FaultRun& run = *killed.run;
  const double kill_ns = killed.kill_ns;

  const auto safety = run.rows("SafetyState");
  const auto fault = first_fault(safety, kill_ns);
  ASSERT_TRUE(fault.has_value());
  EXPECT_EQ(recording_gaps(run, kill_ns, fault->at("stamp_ns")), "")
      << "nothing lost up to the fault";
  const double fault_ms = ms_between(kill_ns, fault->at("stamp_ns"));
  report_ms(name, "supervisor_fault", fault_ms);
  EXPECT_EQ(static_cast<int>(fault->at("reason_code")), 4);
  EXPECT_LE(fault_ms, 5 * 100.0 + 500.0);
  // Until the fault, the controllers answer with the last setpoint held (status bit 1).
  const auto commands = run.rows("JointCommand");
  for (int j = 1; j <= 4; ++j) {
    const auto held = first_after(of_joint(commands, j), kill_ns, [](const Row& r) {
      return (static_cast<int>(r.at("status_bits")) & 0x2) != 0;
    });
    ASSERT_TRUE(held.has_value()) << "joint " << j << " never flagged a held setpoint";
    report_ms(name, "joint" + std::to_string(j) + "_setpoint_held",
              ms_between(kill_ns, held->at("receive_ns")));
  }
  const auto states = run.rows("JointState");
  for (int j = 1; j <= 4; ++j) {
    const auto outcome = stop_outcome(of_joint(states, j), kill_ns);
    ASSERT_FALSE(std::isnan(outcome.disabled_ms)) << "joint " << j << " was never disabled";
    report_ms(name, "joint" + std::to_string(j) + "_disabled", outcome.disabled_ms);
    report(name, "joint" + std::to_string(j) + "_moved_until_disabled", outcome.moved_deg, "deg");
    EXPECT_LE(outcome.disabled_ms, 5000.0);
    EXPECT_LE(outcome.moved_deg, 2.0);
  }
}

TEST(ProcessFault, SupervisorSigkillIsAStopAtTheGateway) {
  const std::string name = "fault_kill_supervisor";
  auto killed = kill_mid_motion(
      FaultRunOptions{name, {"--law", "mrac", "--duration", "60", "--rate", "100"}, 6},
      "supervisor", false);
  ASSERT_TRUE(killed.failure.empty()) << killed.failure;
  if (!killed.skip.empty()) {
    GTEST_SKIP() << killed.skip;
  }
  FaultRun& run = *killed.run;
  const double kill_ns = killed.kill_ns;

  // --safety-timeout-s 0.2: then every drive gets a quick stop.
  const auto states = run.rows("JointState");
  for (int j = 1; j <= 4; ++j) {
    const auto quick = first_after(of_joint(states, j), kill_ns, [](const Row& r) {
      const int s = static_cast<int>(r.at("drive_state"));
      return s != 4;  // left Operation enabled
    });
    ASSERT_TRUE(quick.has_value()) << "joint " << j << " stayed enabled without a SafetyState";
    const double ms = ms_between(kill_ns, quick->at("receive_ns"));
    report_ms(name, "joint" + std::to_string(j) + "_left_operation_enabled", ms);
    // A quick stop: Quick stop active, or already Switch on disabled when the ramp from a slow
    // joint ended within the cycle (a shutdown would show Ready to switch on, 2).
    const int state = static_cast<int>(quick->at("drive_state"));
    EXPECT_TRUE(state == kQuickStopActive || state == 1) << "joint " << j << ": " << state;
    EXPECT_LE(ms, 5 * 210.0);
    EXPECT_GE(ms, 100.0) << "not before the safety timeout";
  }
  const auto stopping = first_after(run.rows("GatewayStatus"), kill_ns,
                                    [](const Row& r) { return r.at("stopping") == 1.0; });
  ASSERT_TRUE(stopping.has_value());
  EXPECT_EQ(recording_gaps(run, kill_ns, kill_ns + 1e9, false), "") << "nothing lost";
  report_ms(name, "gateway_status_stopping", ms_between(kill_ns, stopping->at("receive_ns")));
}

TEST(ProcessFault, ArmSimulatorSigkillIsABusFaultThatTheSupervisorLatches) {
  const std::string name = "fault_kill_arm_sim";
  auto killed = kill_mid_motion(
      FaultRunOptions{name, {"--law", "mrac", "--duration", "60", "--rate", "100"}, 7}, "arm_sim",
      false);
  ASSERT_TRUE(killed.failure.empty()) << killed.failure;
  if (!killed.skip.empty()) {
    GTEST_SKIP() << killed.skip;
  }
  FaultRun& run = *killed.run;
  const double kill_ns = killed.kill_ns;

  const auto states = run.rows("JointState");
  for (int j = 1; j <= 4; ++j) {
    const auto lost = first_after(of_joint(states, j), kill_ns,
                                  [](const Row& r) { return r.at("drive_state") == 255.0; });
    ASSERT_TRUE(lost.has_value()) << "joint " << j << " was never marked lost";
    const double ms = ms_between(kill_ns, lost->at("receive_ns"));
    report_ms(name, "joint" + std::to_string(j) + "_drive_lost", ms);
    EXPECT_LE(ms, 5 * 50.0) << "a TPDO gap over 3 cycles";
  }
  const auto fault = first_fault(run.rows("SafetyState"), kill_ns);
  ASSERT_TRUE(fault.has_value());
  EXPECT_EQ(recording_gaps(run, kill_ns, fault->at("stamp_ns")), "")
      << "nothing lost up to the fault";
  const double fault_ms = ms_between(kill_ns, fault->at("stamp_ns"));
  report_ms(name, "supervisor_fault", fault_ms);
  const int reason = static_cast<int>(fault->at("reason_code"));
  EXPECT_TRUE(reason == 11 || reason == 10) << reason;
  EXPECT_LE(fault_ms, 5 * 100.0);
  const auto still_fault = first_after(
      run.rows("SafetyState"), kill_ns + 2e9, [](const Row&) { return true; }, "stamp_ns");
  ASSERT_TRUE(still_fault.has_value());
  EXPECT_EQ(static_cast<int>(still_fault->at("state")), kFault) << "FAULT is latched";
}

TEST(ProcessFault, JointControllerSigstopIsDetectedLikeADeathAndSigcontDoesNotCrash) {
  const std::string name = "fault_sigstop_joint";
  FaultRun run({name, {"--law", "mrac", "--duration", "60", "--rate", "100"}, 8});
  ASSERT_TRUE(run.wait_for_state(kRunning, 60s));
  std::this_thread::sleep_for(3s);
  const pid_t victim = run.pid("joint3");
  ASSERT_GT(victim, 0);
  const auto stop_ns = static_cast<double>(realtime_ns());
  ASSERT_EQ(::kill(victim, SIGSTOP), 0);
  std::this_thread::sleep_for(2s);
  ASSERT_EQ(::kill(victim, SIGCONT), 0);
  std::this_thread::sleep_for(3s);
  EXPECT_EQ(::kill(victim, 0), 0) << "the controller died after SIGCONT";
  EXPECT_EQ(run.starts("joint3"), 1) << "the controller was restarted";
  ASSERT_TRUE(run.finish().has_value());
  if (const auto why = not_running_at(run, stop_ns); !why.empty()) {
    GTEST_SKIP() << why;
  }

  const auto states = run.rows("JointState");
  const auto quick = first_after(of_joint(states, 3), stop_ns, [](const Row& r) {
    return static_cast<int>(r.at("drive_state")) != 4;
  });
  ASSERT_TRUE(quick.has_value()) << "joint 3 never left Operation enabled";
  const int quick_state = static_cast<int>(quick->at("drive_state"));
  EXPECT_TRUE(quick_state == kQuickStopActive || quick_state == 1) << quick_state;
  const double quick_ms = ms_between(stop_ns, quick->at("receive_ns"));
  report_ms(name, "gateway_quick_stop_seen", quick_ms);
  EXPECT_LE(quick_ms, 5 * 50.0);
  const auto fault = first_fault(run.rows("SafetyState"), stop_ns);
  ASSERT_TRUE(fault.has_value());
  EXPECT_EQ(recording_gaps(run, stop_ns, fault->at("stamp_ns")), "")
      << "nothing lost up to the fault";
  report_ms(name, "supervisor_fault", ms_between(stop_ns, fault->at("stamp_ns")));
  EXPECT_EQ(static_cast<int>(fault->at("reason_code")), 3);
  EXPECT_EQ(static_cast<int>(fault->at("offending_joint")), 3);
  // After SIGCONT the controller publishes again.
  const auto resumed = first_after(of_joint(run.rows("JointCommand"), 3), stop_ns + 2.2e9,
                                   [](const Row&) { return true; });
  EXPECT_TRUE(resumed.has_value()) << "joint 3 never answered again after SIGCONT";
}

}  // namespace
}  // namespace mrac::test
