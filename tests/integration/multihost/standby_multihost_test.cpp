// Hot standby across hosts (docs/safety.md): joint 2's primary alone on one namespace host, its
// backup on another. Cutting the primary's host link mid-motion is, for the rest of the system,
// a silent primary: the backup's commands must be applied within the single-host bounds (switch
// within 4 cycles, at most 3 late commands, no FAULT). When the link comes back the primary,
// which kept its learned gains but missed the motion, restarts its fast state from the new
// measurement and takes the joint back; that switch's |du| is bounded by 0.1 V as well.
// The cut does not touch the gateway's host: cutting that one stops the arm with or without a
// standby (Multihost.CuttingTheJointsOneTwoHostsLink... shows the safe stop).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <thread>

#include "lab_test.hpp"
#include "mrac/common/clock.hpp"
#include "multihost_run.hpp"
#include "system_run.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;
using MultihostStandby = LabTest;
using Row = std::map<std::string, double>;
constexpr double kPeriod_ns = 10e6;  // 100 Hz

// As in multihost_test.cpp: without CAP_NET_ADMIN the case skips with the reason.
#define MRAC_LAB(var, hosts)                     \
  std::string why_##var;                         \
  auto var = NetnsLab::create(hosts, why_##var); \
  if (!(var)) {                                  \
    GTEST_SKIP() << why_##var;                   \
  }

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "multihost.yaml no longer contains: " << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

// deploy/launch/multihost.yaml with joint 2's primary alone on host joints12, joint 1 moved to
// joints34, and joint 2's standby (joint2-backup) on joints34; the gateway and the supervisor
// get ${standby_flag}.
std::string standby_deployment(const std::string& dir) {
  std::string text = read_file(std::string(MRAC_SOURCE_DIR) + "/deploy/launch/multihost.yaml");
  text = replaced(text, "processes: [joint1, joint2]", "processes: [joint2]");
  text = replaced(text, "processes: [joint3, joint4, planner, recorder]",
                  "processes: [joint1, joint3, joint4, planner, recorder, joint2-backup]");
  text = replaced(text, "--stats-json, \"${out}/gateway_stats.json\"]",
                  "--stats-json, \"${out}/gateway_stats.json\", \"${standby_flag}\"]");
  text = replaced(text, "--following-error-deg, \"${following_error_deg}\", \"${lockstep_flag}\"]",
                  "--following-error-deg, \"${following_error_deg}\", \"${lockstep_flag}\", "
                  "\"${standby_flag}\"]");
  text = replaced(text, "  - name: joint2\n", "  - name: joint2\n    standby: true\n");
  const std::string path = dir + "/multihost_standby.yaml";
  std::ofstream(path) << text;
  return path;
}

// The last value of joint 2's GatewayStatus `field` stamped in [from, to].
double gateway_at(const std::vector<Row>& rows, const std::string& field, double from_ns,
                  double to_ns) {
  double value = NAN;
  for (const auto& r : rows) {
    if (r.at("stamp_ns") >= from_ns && r.at("stamp_ns") <= to_ns) {
      value = r.at("drives_1_" + field);
    }
  }
  return value;
}

// |applied voltage| step of joint 2 between the last JointState before `t_ns` and the first
// after `t_ns + period`.
double du_around(const std::vector<Row>& states, double t_ns) {
  double before = NAN;
  double after = NAN;
  for (const auto& r : states) {
    if (static_cast<int>(r.at("joint_id")) != 2) {
      continue;
    }
    if (r.at("receive_ns") < t_ns) {
      before = r.at("applied_voltage_v");
    } else if (r.at("receive_ns") > t_ns + kPeriod_ns && std::isnan(after)) {
      after = r.at("applied_voltage_v");
    }
  }
  return std::abs(after - before);
}

TEST_F(MultihostStandby, CuttingThePrimarysHostLinkHandsTheJointToTheBackupOnAnotherHost) {
  MRAC_LAB(lab, 3);
  const std::string dir = scratch_dir("multihost_standby_files");
  MultihostRun multi(*lab, {"multihost_standby",
                            standby_deployment(dir),
                            {"--law", "mrac_dr", "--duration", "60", "--rate", "100"},
                            47});
  ASSERT_TRUE(multi.wait_for_safety("io", "RUNNING", 60s)) << multi.logs();
  std::this_thread::sleep_for(4s);  // mid-motion
  const double cut_ns = static_cast<double>(realtime_ns());
  ASSERT_TRUE(lab->set_link(multi.index("joints12"), false));
  // set_link runs netns.sh: the link goes down somewhere in [cut_ns, cut_done_ns].
  const double cut_done_ns = static_cast<double>(realtime_ns());
  std::this_thread::sleep_for(3s);
  const double restore_ns = static_cast<double>(realtime_ns());
  ASSERT_TRUE(lab->set_link(multi.index("joints12"), true));
  std::this_thread::sleep_for(3s);
  const double end_ns = static_cast<double>(realtime_ns());
  const auto codes = multi.stop_all();

  const std::string recording = multi.out("joints34") + "/recording";
  const auto gateway = read_csv(recording + "/GatewayStatus.csv");
  const auto states = read_csv(recording + "/JointState.csv");
  for (const auto& r : read_csv(recording + "/SafetyState.csv")) {
    if (r.at("stamp_ns") >= cut_ns - 1e9 && r.at("stamp_ns") <= end_ns) {
      ASSERT_EQ(r.at("state"), 2.0)
          << "SafetyState left RUNNING " << (r.at("stamp_ns") - cut_ns) * 1e-6
          << " ms after the cut, reason " << r.at("reason_code") << "\n"
          << multi.logs();
    }
  }
  for (const auto& r : states) {
    if (static_cast<int>(r.at("joint_id")) == 2 && r.at("receive_ns") >= cut_ns &&
        r.at("receive_ns") <= end_ns) {
      ASSERT_EQ(r.at("drive_state"), 4.0) << "joint 2 left Operation enabled (a stop)";
    }
  }

  const double failover_ns = gateway_at(gateway, "last_switch_ns", cut_ns, restore_ns);
  const double active_cut = gateway_at(gateway, "active_controller", cut_ns + 0.5e9, restore_ns);
  const double late_before = gateway_at(gateway, "late_commands", 0, cut_ns);
  const double late_switch = gateway_at(gateway, "late_commands", 0, cut_ns + 0.5e9);
  const double failover_ms = (failover_ns - cut_ns) * 1e-6;
  const double du_failover = du_around(states, failover_ns);
  const double cut_command_ms = (cut_done_ns - cut_ns) * 1e-6;
  std::printf("FAULT_MEASURE multihost_standby failover_switch %.3f ms\n", failover_ms);
  std::printf("FAULT_MEASURE multihost_standby cut_command %.3f ms\n", cut_command_ms);
  std::printf("FAULT_MEASURE multihost_standby late_commands %.0f cycles\n",
              late_switch - late_before);
  std::printf("FAULT_MEASURE multihost_standby du_at_failover %.3f V\n", du_failover);
  EXPECT_EQ(active_cut, 2.0) << "the backup is not active during the cut";
  EXPECT_GT(failover_ms, 0.0);
  EXPECT_LE(failover_ms, 4 * kPeriod_ns * 1e-6 + cut_command_ms)
      << "the switch took longer than 4 cycles after the cut command returned";
  EXPECT_LE(late_switch - late_before, 3.0);

  const double takeover_ns = gateway_at(gateway, "last_switch_ns", restore_ns, end_ns);
  const double active_end = gateway_at(gateway, "active_controller", end_ns - 1e9, end_ns);
  // Counted from the cut: at start-up the backup may be matched first (the hosts start at
  // different times), and the primary's arrival is then a hand-over too (1 run of 9).
  const double switches = gateway_at(gateway, "controller_switches", cut_ns, end_ns) -
                          gateway_at(gateway, "controller_switches", 0, cut_ns);
  const double du_takeover = du_around(states, takeover_ns);
  std::printf("FAULT_MEASURE multihost_standby takeover_after_restore %.3f ms\n",
              (takeover_ns - restore_ns) * 1e-6);
  std::printf("FAULT_MEASURE multihost_standby du_at_takeover %.3f V\n", du_takeover);
  EXPECT_EQ(switches, 2.0) << "expected the failover and the takeover after the link came back";
  EXPECT_EQ(active_end, 1.0) << "the primary did not take its joint back";
  // The shadowing primary's observer estimates from the applied voltage (docs/mrac_dr.md);
  // from its own command it stepped u by 0.18-0.24 V here.
  EXPECT_LE(du_takeover, 0.1) << "the takeover after the link came back was not bumpless";
  EXPECT_NE(read_file(multi.out("joints12") + "/logs/joint2.log").find("1 resyncs"),
            std::string::npos)
      << "the reconnected primary did not restart its fast state";
  for (const auto& [host, code] : codes) {
    EXPECT_EQ(code, 0) << host << "\n" << multi.logs();
  }
}

}  // namespace
}  // namespace mrac::test
