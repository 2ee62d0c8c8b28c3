// Hot standby (docs/safety.md): joint 2 runs a primary and a backup controller (launch key
// `standby: true`); the primary is SIGKILLed or SIGSTOPped mid-motion at 100 Hz on the paper's
// trajectory with mrac_dr. The gateway must apply the backup's commands within 3 cycles, with
// no FAULT, no stop and no more than 3 late commands, and the run's tracking RMS must stay
// within 10% of the same run without the fault. Each case prints its switch time, late
// commands, |du| at the switch and both RMS values as FAULT_MEASURE lines. With both of a
// joint's controllers dead the arm stops as without a standby (FAULT 3).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <memory>
#include <thread>

#include "fault_run.hpp"
#include "tracking_error.hpp"
#include "mrac/common/clock.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;
constexpr int kRunning = 2;
constexpr int kJoint = 2;
constexpr double kPeriod_ns = 10e6;  // 100 Hz
const std::string kDrive = "drives_" + std::to_string(kJoint - 1) + "_";

FaultRunOptions standby_options(const std::string& name, unsigned salt) {
  // The paper's slow trajectory (docs/experiment.md): sine, T = 20 s.
  FaultRunOptions options(
      name, {"--law", "mrac_dr", "--trajectory", "sine:T=20", "--duration", "14"}, salt);
  options.standby = {"joint" + std::to_string(kJoint)};
  return options;
}

// RMS of joint kJoint's |theta_d - theta| in degrees over JointStates received in [from, to]:
// each JointState against the latest JointSetpoint received before it.
double rms_deg(const FaultRun& run, double from_ns, double to_ns) {
  const auto [sum, n] = squared_tracking_error(run, kJoint, from_ns, to_ns);
  return n == 0 ? NAN : std::sqrt(sum / n);
}

double first_running_ns(const FaultRun& run) {
  for (const auto& r : run.rows("SafetyState")) {
    if (static_cast<int>(r.at("state")) == kRunning) {
      return r.at("stamp_ns");
    }
  }
  return NAN;
}

// The last value of GatewayStatus `field` for kJoint's drive stamped in [from, to].
double gateway_at(const FaultRun& run, const std::string& field, double from_ns, double to_ns) {
  double value = NAN;
  for (const auto& r : run.rows("GatewayStatus")) {
    if (r.at("stamp_ns") >= from_ns && r.at("stamp_ns") <= to_ns) {
      value = r.at(kDrive + field);
    }
  }
  return value;
}

struct Window {
  double from_ns = 0;  // RUNNING + 2 s (the paper's RMS starts at t > 2 s)
  double to_ns = 0;    // RUNNING + 12 s, before the planner ends the run
};

struct StandbyRun {
  std::unique_ptr<FaultRun> run;
  Window window;
  double fault_ns = 0;  // when the primary was killed or stopped
};

// One run; `signal` 0: no fault. The primary gets `signal` 5 s into RUNNING (mid-motion); a
// stopped primary is SIGKILLed after the window, so that it never resumes with a stale state.
StandbyRun run_standby(const std::string& name, unsigned salt, int signal) {
  StandbyRun out;
  out.run = std::make_unique<FaultRun>(standby_options(name, salt));
  FaultRun& run = *out.run;
  EXPECT_TRUE(run.wait_for_state(kRunning, 60s)) << "never RUNNING";
  const double running = first_running_ns(run);
  out.window = {running + 2e9, running + 12e9};
  std::this_thread::sleep_for(5s);
  const std::string primary = "joint" + std::to_string(kJoint);
  if (signal != 0) {
    const pid_t pid = run.pid(primary);
    EXPECT_GT(pid, 0);
    EXPECT_EQ(::kill(pid, signal), 0);
    out.fault_ns = static_cast<double>(realtime_ns());
  }
  while (static_cast<double>(realtime_ns()) < out.window.to_ns + 0.5e9) {
    std::this_thread::sleep_for(100ms);
  }
  if (signal == SIGSTOP) {
    EXPECT_EQ(::kill(run.pid(primary), SIGKILL), 0);
  }
  EXPECT_TRUE(run.finish().has_value());
  return out;
}

double baseline_rms() {
  static const double rms = [] {
    const StandbyRun base = run_standby("standby_baseline", 91, 0);
    const double value = rms_deg(*base.run, base.window.from_ns, base.window.to_ns);
    report("standby_baseline", "rms_joint2", value, "deg");
    EXPECT_EQ(gateway_at(*base.run, "controller_switches", 0, 1e19), 0.0)
        << "the standby took over without a fault";
    return value;
  }();
  return rms;
}

// The failover bounds (docs/safety.md) on a run whose primary got `signal` (SIGKILL or SIGSTOP).
void expect_failover(const std::string& name, unsigned salt, int signal) {
  const double base = baseline_rms();
  const StandbyRun failed = run_standby(name, salt, signal);
  const FaultRun& run = *failed.run;
  const double kill = failed.fault_ns;
  const double end = failed.window.to_ns;

  for (const auto& r : run.rows("SafetyState")) {
    const double t = r.at("stamp_ns");
    if (t >= failed.window.from_ns && t <= end) {
      ASSERT_EQ(static_cast<int>(r.at("state")), kRunning)
          << "SafetyState left RUNNING at " << (t - kill) * 1e-6 << " ms after the fault, reason "
          << r.at("reason_code");
    }
  }
  for (const auto& r : of_joint(run.rows("JointState"), kJoint)) {
    const double t = r.at("receive_ns");
    if (t >= failed.window.from_ns && t <= end) {
      ASSERT_EQ(r.at("drive_state"), 4.0) << "joint 2 left Operation enabled (a stop)";
    }
  }

  // Late commands of the switch: those within 0.5 s of the fault. Later ones must not be the
  // backup's own: joint 2 gets no more of them than joint 1 (a system-wide stall hits both).
  const double late_before = gateway_at(run, "late_commands", 0, kill);
  const double late_switch = gateway_at(run, "late_commands", 0, kill + 0.5e9);
  const double late_after = gateway_at(run, "late_commands", 0, end);
  const auto joint1_late = [&](double to_ns) {
    double value = NAN;
    for (const auto& r : run.rows("GatewayStatus")) {
      if (r.at("stamp_ns") <= to_ns) {
        value = r.at("drives_0_late_commands");
      }
    }
    return value;
  };
  const double joint1_rest = joint1_late(end) - joint1_late(kill + 0.5e9);
  report(name, "late_commands", late_switch - late_before, "cycles");
  report(name, "late_commands_after_switch_joint2", late_after - late_switch, "cycles");
  report(name, "late_commands_after_switch_joint1", joint1_rest, "cycles");
  EXPECT_LE(late_switch - late_before, 3.0);
  EXPECT_LE(late_after - late_switch, joint1_rest) << "the backup was late on its own";

  const double active = gateway_at(run, "active_controller", kill + 0.5e9, end);
  const double switches = gateway_at(run, "controller_switches", kill, end);
  const double switch_ns = gateway_at(run, "last_switch_ns", kill, end);
  EXPECT_EQ(active, 2.0) << "GatewayStatus does not report the backup as active";
  EXPECT_EQ(switches, 1.0);
  const double switch_ms = (switch_ns - kill) * 1e-6;
  report_ms(name, "switch", switch_ms);
  // At most 3 cycles without the backup's command (the late ones above): its first command is
  // applied in the 3rd or 4th cycle after the kill, depending on where in the cycle it fell.
  EXPECT_GT(switch_ms, 0.0);
  EXPECT_LE(switch_ms, 4 * kPeriod_ns * 1e-6) << "the switch took longer than 4 cycles";

  // |du| at the switch: the applied voltage of the cycle before the kill and of the first one
  // after the switch (the held command in between is the last primary's).
  double u_before = NAN;
  double u_after = NAN;
  for (const auto& r : of_joint(run.rows("JointState"), kJoint)) {
    if (r.at("receive_ns") < kill) {
      u_before = r.at("applied_voltage_v");
    } else if (r.at("receive_ns") > switch_ns + kPeriod_ns && std::isnan(u_after)) {
      u_after = r.at("applied_voltage_v");
    }
  }
  report(name, "du_at_switch", std::abs(u_after - u_before), "V");

  const double rms = rms_deg(run, failed.window.from_ns, end);
  report(name, "rms_joint2", rms, "deg");
  report(name, "rms_ratio", rms / base, "x");
  EXPECT_LE(rms, 1.1 * base) << "baseline " << base << " deg";
}

TEST(StandbyFault, ASigkilledPrimaryIsReplacedByItsBackupWithoutAStop) {
  expect_failover("standby_sigkill", 92, SIGKILL);
}

TEST(StandbyFault, ASigstoppedPrimaryIsReplacedByItsBackupWithoutAStop) {
  expect_failover("standby_sigstop", 93, SIGSTOP);
}

TEST(StandbyFault, BothControllersOfAJointDeadIsTheUsualSafeStop) {
  FaultRun run(standby_options("standby_both_dead", 94));
  ASSERT_TRUE(run.wait_for_state(kRunning, 60s)) << "never RUNNING";
  std::this_thread::sleep_for(5s);
  const pid_t primary = run.pid("joint2");
  const pid_t backup = run.pid("joint2-backup");
  ASSERT_GT(primary, 0);
  ASSERT_GT(backup, 0);
  ASSERT_EQ(::kill(primary, SIGKILL), 0);
  ASSERT_EQ(::kill(backup, SIGKILL), 0);
  const double kill = static_cast<double>(realtime_ns());
  std::this_thread::sleep_for(3s);
  ASSERT_TRUE(run.finish().has_value());

  const auto fault = first_after(
      run.rows("SafetyState"), kill, [](const Row& r) { return r.at("state") == 5.0; }, "stamp_ns");
  ASSERT_TRUE(fault) << "no FAULT with both controllers of joint 2 dead";
  report_ms("standby_both_dead", "fault", (fault->at("stamp_ns") - kill) * 1e-6);
  EXPECT_EQ(static_cast<int>(fault->at("reason_code")), 3);
  EXPECT_EQ(static_cast<int>(fault->at("offending_joint")), kJoint);
}

}  // namespace
}  // namespace mrac::test
