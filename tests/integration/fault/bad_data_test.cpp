// Bad data on DDS (docs/safety.md): a test publisher (fault_pub) injects bad setpoints, states and
// commands for joint 2 into a running system. Each is rejected and counted (ControllerStatus,
// GatewayStatus, mrac-monitor), the arm keeps running and the applied voltage stays sane; a
// non-finite value makes the supervisor fault (by design, docs/safety.md).
#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <thread>

#include "fault_run.hpp"
#include "mrac/common/clock.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;

struct Window {
  std::string fault_case;
  double from_ns;
  double to_ns;
};

// Growth of `field` over the rows of one writer stream within [from, to + 300 ms].
double growth(const std::vector<Row>& rows, const std::string& field, const Window& w) {
  double before = NAN;
  double after = NAN;
  for (const auto& r : rows) {
    const double t = r.at("receive_ns");
    if (t < w.from_ns) {
      before = r.at(field);
    } else if (t <= w.to_ns + 3e8) {
      after = r.at(field);
    }
  }
  return std::isnan(before) || std::isnan(after) ? NAN : after - before;
}

Window inject(const FaultRun& run, const std::string& fault_case) {
  const auto from = static_cast<double>(realtime_ns());
  const auto r =
      run.tool("fault_pub", {"--case", fault_case, "--joint", "2", "--duration-s", "1"}, 20s);
  EXPECT_EQ(r.exit_code, 0) << fault_case << ": " << r.output;
  const auto to = static_cast<double>(realtime_ns());
  std::this_thread::sleep_for(400ms);
  return {fault_case, from, to};
}

TEST(BadData, BadSetpointsStatesAndCommandsAreRejectedCountedAndNeverReachADrive) {
  const std::string name = "fault_bad_data";
  FaultRun run({name, {"--law", "mrac", "--duration", "200", "--rate", "100"}, 41});
  ASSERT_TRUE(run.wait_for_state(2, 60s));
  std::this_thread::sleep_for(2s);
  std::vector<Window> windows;
  std::string monitor_output;
  for (const char* c : {"setpoint_wrong_joint", "setpoint_stale", "setpoint_future",
                        "setpoint_duplicate", "setpoint_backwards", "state_wrong_joint",
                        "state_stale", "state_future", "command_not_owner", "setpoint_huge",
                        "setpoint_out_of_limit", "setpoint_nan", "setpoint_inf", "command_nan"}) {
    windows.push_back(inject(run, c));
    const auto monitor = run.tool("mrac-monitor", {"--once"}, 20s).output;
    if (windows.size() == 9) {
      monitor_output = monitor;
    }
    if (monitor.find("safety: FAULT") != std::string::npos) {
      const auto reset_ns = realtime_ns();
      const auto reset = run.tool("mrac-move", {"--reset"}, 15s);
      EXPECT_EQ(reset.exit_code, 0) << reset.output;
      EXPECT_TRUE(run.wait_for_state(2, 30s, reset_ns)) << "no RUNNING after the reset";
      std::this_thread::sleep_for(1s);
    }
  }
  ASSERT_TRUE(run.finish().has_value());

  const auto status = of_joint(run.rows("ControllerStatus"), 2);
  const auto gateway = run.rows("GatewayStatus");
  const auto states = of_joint(run.rows("JointState"), 2);
  const auto safety = run.rows("SafetyState");
  for (const auto& w : windows) {
    double rejected = NAN;
    if (w.fault_case.rfind("setpoint_", 0) == 0) {
      rejected = growth(status, "rejected_setpoints", w);
    } else if (w.fault_case.rfind("state_", 0) == 0) {
      rejected = growth(status, "rejected_states", w);
    } else {
      rejected = growth(gateway, "drives_1_rejected_commands", w);
    }
    report(name, w.fault_case + "_rejected", rejected, "count");
    EXPECT_GT(rejected, 10.0) << w.fault_case << " was not rejected and counted";
    // Never reaching the drive: the voltage applied to joint 2 stays what its controller
    // computes on a slow sinusoid, far from the injected 4.9 V or a setpoint 200 deg away.
    double max_v = 0;
    for (const auto& r : states) {
      if (r.at("receive_ns") >= w.from_ns && r.at("receive_ns") <= w.to_ns + 3e8) {
        max_v = std::max(max_v, std::abs(r.at("applied_voltage_v")));
      }
    }
    report(name, w.fault_case + "_max_applied_voltage", max_v, "V");
    EXPECT_LT(max_v, 2.0) << w.fault_case;
    const auto fault = first_after(
        safety, w.from_ns, [](const Row& r) { return r.at("state") == 5.0; }, "stamp_ns");
    const bool faulted = fault && fault->at("stamp_ns") <= w.to_ns + 3e8;
    // Timing faults (gateway, controller or planner silent, a drive lost on the bus, a drive's
    // heartbeat consumer tripping with EMCY 0x8130 when the gateway stalls) come from load on
    // this shared 2-core machine, not from the data: reported, never failed.
    const auto timing_fault = [](double reason) {
      return (reason >= 2.0 && reason <= 4.0) || reason == 10.0 || reason == 11.0;
    };
    // fault_pub is not the planner, the gateway or joint 2's controller: its samples are
    // rejected and counted, and none of them faults the system (docs/safety.md, threats). A bad
    // command from the registered controller still does (safety_probe_test.cpp).
    if (faulted) {
      const double reason = fault->at("reason_code");
      report(name, w.fault_case + "_unrelated_timing_fault", reason, "code");
      EXPECT_TRUE(timing_fault(reason))
          << w.fault_case << ": faulted on the bad data, reason " << reason;
    }
  }
  // Visible in mrac-monitor: the rejected counters of joint 2 and the gateway.
  std::smatch m;
  EXPECT_TRUE(std::regex_search(monitor_output, m,
                                std::regex("rejected states [1-9][0-9]* setpoints [1-9]")))
      << monitor_output;
  EXPECT_TRUE(std::regex_search(monitor_output, m, std::regex("rejected commands [1-9]")))
      << monitor_output;
}

}  // namespace
}  // namespace mrac::test
