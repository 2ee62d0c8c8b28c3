// The whole system over namespace hosts (docs/deployment.md): the shipped deployments
// deploy/launch/multihost.yaml (3 hosts) and multihost7.yaml (7 hosts), one mrac-launch --host
// per namespace, real DDS over the bridge, CAN-ETH on the io host's loopback.
#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <thread>

#include "lab_test.hpp"
#include "lockstep_rms.hpp"
#include "mrac/common/clock.hpp"
#include "multihost_run.hpp"
#include "system_run.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;
using Multihost = LabTest;
using Row = std::map<std::string, double>;
constexpr double kDegPerRad = 57.29577951308232;
constexpr double kQuickStopActive = 5.0;
constexpr double kOperationEnabled = 4.0;
constexpr double kFault = 5.0;

std::vector<Row> csv(const std::string& path) { return read_csv(path); }

// The mrac-report RMS tracking errors (deg, per joint) of a run's output folder.
std::vector<double> report_rms(const std::string& out, const std::string& recording_dir,
                               const std::string& duration) {
  const auto r = run({bin_path("mrac-report"), recording_dir, "--law", "mrac", "--duration",
                      duration, "--json", out + "/report.json"},
                     60s, out + "/report.log");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return rms_after(read_file(out + "/report.json"), 0);
}

struct Loop {
  double cycles = 0, late = 0, latency_p50_us = 0, latency_p99_us = 0;
};
Loop loop_stats(const std::string& path) {
  const std::string stats = read_file(path);
  Loop loop;
  loop.cycles = json_number(stats, "cycles").value_or(0);
  loop.late = json_number(stats, "late_commands").value_or(-1);
  loop.latency_p50_us = json_nested_number(stats, "latency_us", "p50").value_or(NAN);
  loop.latency_p99_us = json_nested_number(stats, "latency_us", "p99").value_or(NAN);
  return loop;
}

// mrac-launch sim.yaml on this host's loopback (the single-host reference), in the caller's
// network namespace.
ChildProcess single_host(const std::string& out, unsigned salt,
                         const std::vector<std::string>& args) {
  const unsigned port = 20000U + (static_cast<unsigned>(getpid()) * 31U + salt * 2U) % 20000U;
  return ChildProcess::start(
      launch_argv(std::string(MRAC_SOURCE_DIR) + "/deploy/launch/sim.yaml",
                  test_domain_id(salt * 17 + 3), out, port, "deploy/robots/arm4_ideal.yaml", args),
      out + "/launch_stdout.log");
}

#define MRAC_LAB(var, hosts)                     \
  std::string why_##var;                         \
  auto var = NetnsLab::create(hosts, why_##var); \
  if (!(var)) {                                  \
    GTEST_SKIP() << why_##var;                   \
  }

// The single-host references: the in-process experiment (mrac-experiment: the same laws, arm
// and lock-step cycle in one process), which the 3-host run must equal within 0.1 %, and
// sim.yaml on this host's loopback, printed next to it. The latter is not asserted here: in 1
// of 4 runs (09:38 UTC, load 8) it alone came out different (joint 1 0.160 deg against 0.234),
// a single-host nondeterminism that System.LockStep... bounds at 1 % (docs/deployment.md).
TEST_F(Multihost, LockStepPaperRunAcrossThreeHostsEqualsTheSingleHostRunWithinAThousandth) {
  MRAC_LAB(lab, 3);
  const std::vector<std::string> args = {"--lockstep", "--law",      "mrac", "--trajectory",
                                         "sine:T=20",  "--duration", "40",   "--timeout",
                                         "200"};
  const std::string single_out = scratch_dir("multihost_lockstep_single");
  // mrac-experiment's in-process run; in_process_rms() expects its exit 0 and its slow run.
  const std::vector<double> in_process = in_process_rms(single_out);
  ASSERT_EQ(in_process.size(), 4U);
  auto single = single_host(single_out, 41, args);
  MultihostRun multi(*lab, {"multihost_lockstep", "deploy/launch/multihost.yaml", args, 42});
  const auto multi_code = multi.launcher("joints34").wait_for(230s);  // the planner ends the run
  const auto single_code = single.wait_for(60s);
  ASSERT_TRUE(multi_code.has_value()) << multi.logs();
  ASSERT_EQ(*multi_code, 0) << multi.logs();
  multi.stop_all();
  const auto measured = report_rms(multi.out(), multi.out("joints34"), "40");
  const auto loopback = single_code == 0 ? report_rms(single_out, single_out, "40")
                                         : std::vector<double>(4, NAN);
  ASSERT_EQ(measured.size(), 4U);
  ASSERT_EQ(loopback.size(), 4U);
  for (std::size_t j = 0; j < 4; ++j) {
    std::printf("MULTIHOST lockstep joint %zu RMS: 3 hosts %.6f deg, single host in-process "
                "%.6f deg, single host sim.yaml %.6f deg\n",
                j + 1, measured[j], in_process[j], loopback[j]);
    EXPECT_NEAR(measured[j], in_process[j], 0.001 * in_process[j]) << "joint " << j + 1;
  }
}

TEST_F(Multihost, RealTime100HzFor30sAcrossThreeHostsHasAtMostAThousandthLateCommands) {
  MRAC_LAB(lab, 3);
  const std::vector<std::string> args = {"--law", "mrac", "--duration", "30", "--rate", "100"};
  Loop multi_loop;
  {
    MultihostRun multi(*lab, {"multihost_rt100", "deploy/launch/multihost.yaml", args, 43});
    const auto code = multi.launcher("joints34").wait_for(120s);
    ASSERT_TRUE(code.has_value()) << multi.logs();
    EXPECT_EQ(*code, 0) << multi.logs();
    multi.stop_all();
    multi_loop = loop_stats(multi.out("io") + "/gateway_stats.json");
  }
  const std::string single_out = scratch_dir("multihost_rt100_single");
  auto single = single_host(single_out, 44, args);
  ASSERT_EQ(single.wait_for(120s).value_or(-1), 0) << read_file(single_out + "/logs/launch.log");
  const Loop single_loop = loop_stats(single_out + "/gateway_stats.json");
  std::printf(
      "MULTIHOST rt100 3 hosts: %.0f cycles, %.0f late of %.0f commands, loop latency "
      "p50 %.0f us p99 %.0f us | single host: %.0f cycles, %.0f late, p50 %.0f us p99 "
      "%.0f us\n",
      multi_loop.cycles, multi_loop.late, 4 * multi_loop.cycles, multi_loop.latency_p50_us,
      multi_loop.latency_p99_us, single_loop.cycles, single_loop.late, single_loop.latency_p50_us,
      single_loop.latency_p99_us);
  EXPECT_GE(multi_loop.cycles, 2900.0);
  EXPECT_GE(multi_loop.late, 0.0) << "no late_commands in gateway_stats.json";
  EXPECT_LE(multi_loop.late, 0.001 * 4.0 * multi_loop.cycles);
}

TEST_F(Multihost, CuttingTheJointsOneTwoHostsLinkQuickStopsAndFaultsAndAResetBringsRunningBack) {
  MRAC_LAB(lab, 3);
  MultihostRun multi(*lab, {"multihost_link_cut",
                            "deploy/launch/multihost.yaml",
                            {"--law", "mrac", "--duration", "90", "--rate", "100"},
                            45});
  ASSERT_TRUE(multi.wait_for_safety("io", "RUNNING", 60s)) << multi.logs();
  std::this_thread::sleep_for(3s);  // mid-motion
  const double cut_ns = static_cast<double>(realtime_ns());
  ASSERT_TRUE(lab->set_link(multi.index("joints12"), false));
  ASSERT_TRUE(multi.wait_for_safety("io", "FAULT", 20s)) << multi.logs();
  std::this_thread::sleep_for(1s);
  ASSERT_TRUE(lab->set_link(multi.index("joints12"), true));
  std::this_thread::sleep_for(2s);  // the controllers see JointState again

  const std::string recording = multi.out("joints34") + "/recording";
  // The safe reaction (docs/safety.md, "controller silent"): the gateway substitutes 3
  // commands, then quick-stops the drive; the supervisor latches FAULT reason 3.
  double quick_ms[2] = {NAN, NAN};
  for (const auto& r : csv(recording + "/JointState.csv")) {
    const int j = static_cast<int>(r.at("joint_id"));
    if ((j == 1 || j == 2) && r.at("receive_ns") >= cut_ns && std::isnan(quick_ms[j - 1]) &&
        r.at("drive_state") != kOperationEnabled) {
      quick_ms[j - 1] = (r.at("receive_ns") - cut_ns) / 1e6;
      EXPECT_TRUE(r.at("drive_state") == kQuickStopActive || r.at("drive_state") == 1.0)
          << "joint " << j << " drive_state " << r.at("drive_state");
    }
  }
  double fault_ms = NAN;
  double reason = NAN;
  for (const auto& r : csv(recording + "/SafetyState.csv")) {
    if (r.at("stamp_ns") >= cut_ns && r.at("state") == kFault) {
      fault_ms = (r.at("stamp_ns") - cut_ns) / 1e6;
      reason = r.at("reason_code");
      break;
    }
  }
  std::printf(
      "MULTIHOST link cut: joint 1 quick stop %.0f ms, joint 2 %.0f ms, FAULT %.0f ms "
      "(reason %.0f)\n",
      quick_ms[0], quick_ms[1], fault_ms, reason);
  // 5 cycles measured on one host (47 ms); bound 5x. FAULT: silence timeout 100 ms or the
  // quick stop, whichever first; bound 5x the 100 ms.
  EXPECT_LE(quick_ms[0], 250.0);
  EXPECT_LE(quick_ms[1], 250.0);
  EXPECT_LE(fault_ms, 500.0);
  EXPECT_EQ(reason, 3.0) << "controller silent";

  const double reset_ns = static_cast<double>(realtime_ns());
  const auto reset = multi.tool("io", "mrac-move", {"--reset"}, 15s);
  ASSERT_EQ(reset.exit_code, 0) << reset.output;
  bool running = false;
  for (int i = 0; i < 100 && !running; ++i) {
    for (const auto& r : csv(recording + "/SafetyState.csv")) {
      running = running || (r.at("stamp_ns") >= reset_ns && r.at("state") == 2.0);
    }
    std::this_thread::sleep_for(200ms);
  }
  EXPECT_TRUE(running) << "no RUNNING after the reset\n" << multi.logs();
}

TEST_F(Multihost, SevenHostsReachRunningAndCompleteAPointToPointMove) {
  MRAC_LAB(lab, 7);
  MultihostRun multi(
      *lab, {"multihost_seven",
             "deploy/launch/multihost7.yaml",
             {"--law", "mrac_dr", "--trajectory", "hold", "--duration", "60", "--rate", "100"},
             46});
  ASSERT_TRUE(multi.wait_for_safety("motion", "RUNNING", 60s)) << multi.logs();
  std::this_thread::sleep_for(1s);
  const auto move = multi.tool("motion", "mrac-move", {"--goal", "20,-15,10,25"}, 20s);
  EXPECT_EQ(move.exit_code, 0) << move.output;
  std::this_thread::sleep_for(8s);  // settling, as the single-host System.PointToPoint... test
  multi.stop_all();
  const std::array<double, 4> goal_deg = {20.0, -15.0, 10.0, 25.0};
  std::array<double, 4> final_deg = {NAN, NAN, NAN, NAN};
  for (const auto& r : csv(multi.out("motion") + "/recording/JointState.csv")) {
    const int j = static_cast<int>(r.at("joint_id"));
    if (j >= 1 && j <= 4) {
      final_deg[static_cast<std::size_t>(j - 1)] = r.at("position_rad") * kDegPerRad;
    }
  }
  for (std::size_t j = 0; j < 4; ++j) {
    std::printf("MULTIHOST seven hosts joint %zu: final %.3f deg, goal %.1f deg\n", j + 1,
                final_deg[j], goal_deg[j]);
    EXPECT_NEAR(final_deg[j], goal_deg[j], 0.5) << "joint " << j + 1;  // as on one host
  }
}

}  // namespace
}  // namespace mrac::test
