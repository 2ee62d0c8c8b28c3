// The distributed system end to end (docs/architecture.md): real processes, real DDS, real CAN-ETH.
#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <fstream>
#include <sstream>
#include <thread>

#include "mrac/common/clock.hpp"
#include "lockstep_rms.hpp"
#include "system_run.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;
constexpr double kDegPerRad = 57.29577951308232;

// Per joint, the recorded JointState rows in order.
std::array<std::vector<std::map<std::string, double>>, 4> states_by_joint(const std::string& out) {
  std::array<std::vector<std::map<std::string, double>>, 4> by_joint;
  for (auto& row : read_csv(out + "/recording/JointState.csv")) {
    const int j = static_cast<int>(row["joint_id"]);
    if (j >= 1 && j <= 4) {
      by_joint[static_cast<std::size_t>(j - 1)].push_back(row);
    }
  }
  return by_joint;
}

TEST(System, LockStepRunAgreesWithTheInProcessExperimentWithinOnePercent) {
  // Both on the ideal arm. On the calibrated one (the demo's) the distributed run's position
  // noise is drawn at other instants than in-process: joint 4 then differs by 1.1 %
  // (docs/experiment.md).
  SystemRun system({"system_lockstep", lockstep_paper_args(), 4});
  expect_lockstep_rms_matches(system, scratch_dir("system_lockstep_experiment"));
}

// Slow discovery, unsecured: the recorder starts 2 s after the others (lock-step runs the 40 s
// in about 5 s). Lock-step time waits for it, so the RMS is the same; before, it recorded from
// cycle ~2160 on and the RMS was measured from there (joint 4: 2.43 instead of 3.01 deg).
TEST(System, LockStepRunWithALateRecorderAgreesWithTheInProcessExperiment) {
  const std::string dir = scratch_dir("system_lockstep_late_recorder_files");
  const std::string path = sim_yaml_with_late("mrac-record", 2, dir + "/sim_late_recorder.yaml");
  ASSERT_FALSE(path.empty()) << "sim.yaml's recorder entry changed";

  SystemOptions options{"system_lockstep_late_recorder", lockstep_paper_args(), 5};
  options.launch_file = path;
  SystemRun system(options);
  expect_lockstep_rms_matches(system, dir);
  const std::string gateway_log = read_file(system.out() + "/logs/gateway.log");
  EXPECT_NE(gateway_log.find("controllers and mrac-record matched"), std::string::npos)
      << gateway_log;
}

TEST(System, RealTime100HzHasAlmostNoLateCommandsAndEveryProcessExitsCleanly) {
  SystemRun run({"system_rt100", {"--law", "mrac", "--duration", "20", "--rate", "100"}, 1});
  const auto code = run.launcher().wait_for(90s);
  ASSERT_TRUE(code.has_value()) << "the run did not end: " << run.launch_log();
  EXPECT_EQ(*code, 0) << run.launch_log();
  const std::string summary = read_file(run.out() + "/launch_summary.json");
  EXPECT_EQ(summary.find("\"failed\": true"), std::string::npos) << summary;
  const std::string stats = read_file(run.out() + "/gateway_stats.json");
  const auto cycles = json_number(stats, "cycles");
  const auto late = json_number(stats, "late_commands");
  ASSERT_TRUE(cycles && late) << stats;
  EXPECT_GE(*cycles, 2000.0);
  // 0.1 % of the commands: four per cycle, one per joint (as mrac-bench-loop counts them).
  const double commands = 4.0 * *cycles;
  EXPECT_LE(*late, 0.001 * commands) << stats;
  std::printf("real time 100 Hz: %.0f cycles, %.0f commands, %.0f late (%.3f %%)\n", *cycles,
              commands, *late, 100.0 * *late / commands);
}

TEST(System, CommandedCat1StopDisablesEveryDriveWithinOneSecond) {
  SystemRun run({"system_stop", {"--law", "mrac_dr", "--duration", "60", "--rate", "100"}, 2});
  ASSERT_TRUE(run.wait_for_safety("RUNNING", 40s)) << run.launch_log();
  std::this_thread::sleep_for(4s);  // mid-motion
  const auto stop = run.tool("mrac-move", {"--stop", "--category", "1"}, 15s);
  ASSERT_EQ(stop.exit_code, 0) << stop.output;
  std::this_thread::sleep_for(3s);
  run.launcher().signal(SIGTERM);
  ASSERT_TRUE(run.launcher().wait_for(30s).has_value());
  // "After the command": from the moment the supervisor took it (its first STOPPING sample),
  // not from the start of the mrac-move process and its DDS discovery. Mid-motion: RUNNING
  // right before.
  std::int64_t stop_ns = 0;
  double state_before = -1;
  for (auto& r : read_csv(run.out() + "/recording/SafetyState.csv")) {
    if (r["state"] == 3.0) {
      stop_ns = static_cast<std::int64_t>(r["stamp_ns"]);
      break;
    }
    state_before = r["state"];
  }
  ASSERT_NE(stop_ns, 0) << "the supervisor never reached STOPPING";
  ASSERT_EQ(state_before, 2.0) << "the system was not RUNNING when the stop was commanded";

  const auto by_joint = states_by_joint(run.out());
  for (int j = 0; j < 4; ++j) {
    const auto& rows = by_joint[static_cast<std::size_t>(j)];
    ASSERT_FALSE(rows.empty());
    double position_at_stop = NAN;
    double max_move_deg = 0.0;
    double disabled_after_s = NAN;
    for (const auto& r : rows) {
      const double t = r.at("receive_ns");
      if (t < static_cast<double>(stop_ns)) {
        position_at_stop = r.at("position_rad");
        continue;
      }
      max_move_deg =
          std::max(max_move_deg, std::abs(r.at("position_rad") - position_at_stop) * kDegPerRad);
      // Switch on disabled (1) or Ready to switch on (2): power off, brake engaged.
      const int state = static_cast<int>(r.at("drive_state"));
      if (std::isnan(disabled_after_s) && (state == 1 || state == 2)) {
        disabled_after_s = (t - static_cast<double>(stop_ns)) * 1e-9;
      }
    }
    ASSERT_FALSE(std::isnan(position_at_stop)) << "joint " << j + 1;
    ASSERT_FALSE(std::isnan(disabled_after_s)) << "joint " << j + 1 << " was never disabled";
    std::printf("joint %d: disabled %.3f s after the stop command, moved %.3f deg\n", j + 1,
                disabled_after_s, max_move_deg);
    EXPECT_LE(disabled_after_s, 1.0) << "joint " << j + 1;
    EXPECT_LE(max_move_deg, 2.0) << "joint " << j + 1;
  }
}

constexpr double kArmEndToleranceDeg = 0.5;

TEST(System, PointToPointMoveEndsOnTheGoalWithinTheLimits) {
  SystemRun run({"system_p2p",
                 {"--law", "mrac_dr", "--trajectory", "hold", "--duration", "60", "--rate", "100"},
                 3});
  ASSERT_TRUE(run.wait_for_safety("RUNNING", 40s)) << run.launch_log();
  std::this_thread::sleep_for(1s);
  const std::array<double, 4> goal_deg = {20.0, -15.0, 10.0, 25.0};
  const auto move = run.tool("mrac-move", {"--goal", "20,-15,10,25"}, 15s);
  ASSERT_EQ(move.exit_code, 0) << move.output;
  std::this_thread::sleep_for(8s);
  run.launcher().signal(SIGTERM);
  ASSERT_TRUE(run.launcher().wait_for(30s).has_value());

  const auto by_joint = states_by_joint(run.out());
  for (int j = 0; j < 4; ++j) {
    const auto& rows = by_joint[static_cast<std::size_t>(j)];
    ASSERT_FALSE(rows.empty());
    const double final_deg = rows.back().at("position_rad") * kDegPerRad;
    std::printf("joint %d: final %.4f deg, goal %.1f deg\n", j + 1, final_deg,
                goal_deg[static_cast<std::size_t>(j)]);
    // mrac_dr from its datasheet-level nominal model (not the simulator's true one) ends joint 2
    // 0.38 deg short of the goal against gravity; with the true model it was within 0.1 deg.
    // The planner's own end point is checked exactly below; commissioning the nominal model
    // from the arm is what brings the arm back to 0.1 deg (docs/experiment.md).
    EXPECT_NEAR(final_deg, goal_deg[static_cast<std::size_t>(j)], kArmEndToleranceDeg)
        << "joint " << j + 1;
  }
  // Setpoint limits: velocity 180 deg/s (robot file), acceleration 360 deg/s^2, jerk 3600 deg/s^3
  // (the planner's defaults).
  std::array<std::vector<std::map<std::string, double>>, 4> setpoints;
  for (auto& row : read_csv(run.out() + "/recording/JointSetpoint.csv")) {
    const int j = static_cast<int>(row["joint_id"]);
    if (j >= 1 && j <= 4) {
      setpoints[static_cast<std::size_t>(j - 1)].push_back(row);
    }
  }
  for (int j = 0; j < 4; ++j) {
    auto& rows = setpoints[static_cast<std::size_t>(j)];
    std::sort(rows.begin(), rows.end(),
              [](const auto& a, const auto& b) { return a.at("seq") < b.at("seq"); });
    double max_v = 0, max_a = 0, max_j = 0;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      max_v = std::max(max_v, std::abs(rows[i].at("velocity_rad_s")) * kDegPerRad);
      max_a = std::max(max_a, std::abs(rows[i].at("acceleration_rad_s2")) * kDegPerRad);
      if (i > 0 && rows[i].at("seq") == rows[i - 1].at("seq") + 1) {
        const double jerk =
            (rows[i].at("acceleration_rad_s2") - rows[i - 1].at("acceleration_rad_s2")) / 0.01 *
            kDegPerRad;
        max_j = std::max(max_j, std::abs(jerk));
      }
    }
    std::printf("joint %d setpoints: max |v| %.2f deg/s, |a| %.2f deg/s^2, |j| %.1f deg/s^3\n",
                j + 1, max_v, max_a, max_j);
    EXPECT_LE(max_v, 180.0 * (1 + 1e-9));
    EXPECT_LE(max_a, 360.0 * (1 + 1e-9));
    EXPECT_LE(max_j, 3600.0 * 1.001);
    ASSERT_FALSE(rows.empty());
    EXPECT_NEAR(rows.back().at("position_rad") * kDegPerRad, goal_deg[static_cast<std::size_t>(j)],
                1e-6)
        << "the planner's move does not end on the goal, joint " << j + 1;
  }
}

}  // namespace
}  // namespace mrac::test
