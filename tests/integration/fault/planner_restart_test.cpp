// A restarted planner (docs/safety.md): the launcher restarts a SIGKILLed planner while the
// arm is far from the trajectory's start; the new planner holds where the arm is, so after
// `mrac-move --reset` the supervisor stays RUNNING (before, it faulted on the following error,
// reason 7, 20-40 ms later: the new planner started the sine from its configured q(0)), and a
// later move starts from the held position.
#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <thread>

#include "fault_run.hpp"
#include "mrac/common/clock.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;
constexpr double kDegPerRad = 57.29577951308232;
constexpr int kRunning = 2;
constexpr int kFault = 5;

TEST(PlannerRestart, ARestartedPlannerHoldsTheMeasuredPositionAndRunsOnAfterAReset) {
  const std::string name = "fault_planner_restart";
  FaultRunOptions options{name, {"--law", "mrac", "--duration", "60", "--rate", "100"}, 43, false};
  options.restart = {"planner"};
  FaultRun run(options);
  ASSERT_TRUE(run.wait_for_state(kRunning, 60s));
  std::this_thread::sleep_for(5s);  // a quarter of the 20 s sine: about 30 deg out
  const pid_t victim = run.pid("planner");
  ASSERT_GT(victim, 0);
  const auto kill_ns = static_cast<double>(realtime_ns());
  ASSERT_EQ(::kill(victim, SIGKILL), 0);
  for (const auto& r : run.rows("SafetyState")) {
    if (r.at("stamp_ns") < kill_ns - 0.6e9 && r.at("stamp_ns") > kill_ns - 2.5e9 &&
        r.at("state") != kRunning) {
      GTEST_SKIP() << "not RUNNING before the kill (state " << r.at("state") << ", reason "
                   << r.at("reason_code") << "): machine overloaded";
    }
  }
  const auto killed = std::chrono::steady_clock::now();
  while (run.starts("planner") < 2 && std::chrono::steady_clock::now() - killed < 20s) {
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_EQ(run.starts("planner"), 2) << "the planner was not restarted";
  std::this_thread::sleep_for(3s);  // the new planner sees the FAULT its predecessor's death caused

  const auto reset_ns = static_cast<double>(realtime_ns());
  const auto reset = run.tool("mrac-move", {"--reset"}, 15s);
  ASSERT_EQ(reset.exit_code, 0) << reset.output;
  ASSERT_TRUE(run.wait_for_state(kRunning, 20s, static_cast<std::int64_t>(reset_ns)))
      << "no RUNNING after the reset";
  std::this_thread::sleep_for(3s);

  // A later motion request starts from the held position: 10 deg back on every joint.
  std::set<double> old_writers;
  for (const auto& r : run.rows("JointSetpoint")) {
    if (r.at("receive_ns") < kill_ns) {
      old_writers.insert(r.at("writer_id"));
    }
  }
  std::map<int, double> held_rad;
  for (const auto& r : run.rows("JointSetpoint")) {
    if (!old_writers.contains(r.at("writer_id"))) {
      held_rad[static_cast<int>(r.at("joint_id"))] = r.at("position_rad");
    }
  }
  ASSERT_EQ(held_rad.size(), 4u) << "no setpoint of the new planner for some joint";
  std::string goal;
  std::map<int, double> goal_deg;
  for (const auto& [joint, position_rad] : held_rad) {
    goal_deg[joint] = std::round(position_rad * kDegPerRad) - 10.0;
    if (!goal.empty()) {
      goal += ',';
    }
    goal += std::to_string(goal_deg[joint]);
  }
  const auto move_ns = static_cast<double>(realtime_ns());
  const auto move = run.tool("mrac-move", {"--goal", goal, "--speed", "0.5"}, 15s);
  ASSERT_EQ(move.exit_code, 0) << move.output;
  std::this_thread::sleep_for(4s);
  const auto end_ns = static_cast<double>(realtime_ns());
  ASSERT_TRUE(run.finish().has_value());

  // RUNNING from the reset on, and no FAULT.
  const auto safety = run.rows("SafetyState");
  double running_ns = NAN;
  for (const auto& r : safety) {
    if (r.at("stamp_ns") < reset_ns || r.at("stamp_ns") > end_ns) {
      continue;
    }
    if (std::isnan(running_ns) && r.at("state") == kRunning) {
      running_ns = r.at("stamp_ns");
    }
    if (!std::isnan(running_ns)) {
      EXPECT_EQ(r.at("state"), kRunning)
          << "left RUNNING " << (r.at("stamp_ns") - running_ns) * 1e-6
          << " ms after the reset; reason " << r.at("reason_code");
      EXPECT_NE(r.at("state"), kFault);
    }
  }
  ASSERT_FALSE(std::isnan(running_ns));
  report_ms(name, "running_for_after_reset", (end_ns - running_ns) * 1e-6);

  // The arm was away from the sine's start (0) when the planner died.
  const auto states = run.rows("JointState");
  std::map<std::pair<int, double>, double> measured;  // (joint, seq) -> position
  double away_deg = 0;
  for (const auto& r : states) {
    const int joint = static_cast<int>(r.at("joint_id"));
    measured[{joint, r.at("seq")}] = r.at("position_rad");
    if (r.at("receive_ns") < kill_ns) {
      away_deg = std::max(away_deg, std::abs(r.at("position_rad")) * kDegPerRad);
    }
  }
  report(name, "arm_away_from_start_at_kill", away_deg, "deg");
  ASSERT_GT(away_deg, 5.0) << "the case needs the arm away from q(0)";

  // The new planner's setpoints: the first within a small distance of the measured position,
  // then held there until the request (a sine from q(0) would be tens of degrees away), then a
  // move without a step from there to the goal.
  struct JointSetpoints {
    std::optional<double> first_rad;
    double first_from_measured_deg = NAN;
    double hold_drift_deg = 0;
    double largest_step_deg = 0;
    double last_rad = NAN;
  };
  std::map<int, JointSetpoints> joints;
  double tracking_after_reset_deg = 0;
  for (const auto& r : run.rows("JointSetpoint")) {
    if (old_writers.contains(r.at("writer_id"))) {
      continue;
    }
    const int joint = static_cast<int>(r.at("joint_id"));
    JointSetpoints& j = joints[joint];
    const double position_rad = r.at("position_rad");
    // A setpoint is for cycle seq (or seq + 1): compare with the latest measured position.
    auto it = measured.find({joint, r.at("seq")});
    if (it == measured.end()) {
      it = measured.find({joint, r.at("seq") - 1});
    }
    if (!j.first_rad) {
      j.first_rad = position_rad;
      if (it != measured.end()) {
        j.first_from_measured_deg = std::abs(position_rad - it->second) * kDegPerRad;
      }
    }
    if (r.at("receive_ns") < move_ns) {
      j.hold_drift_deg =
          std::max(j.hold_drift_deg, std::abs(position_rad - *j.first_rad) * kDegPerRad);
    }
    if (!std::isnan(j.last_rad)) {
      j.largest_step_deg =
          std::max(j.largest_step_deg, std::abs(position_rad - j.last_rad) * kDegPerRad);
    }
    j.last_rad = position_rad;
    if (r.at("receive_ns") > running_ns && it != measured.end()) {
      tracking_after_reset_deg =
          std::max(tracking_after_reset_deg, std::abs(position_rad - it->second) * kDegPerRad);
    }
  }
  ASSERT_EQ(joints.size(), 4u);
  for (const auto& [joint, j] : joints) {
    const std::string id = "joint" + std::to_string(joint);
    report(name, id + "_first_setpoint_from_measured", j.first_from_measured_deg, "deg");
    report(name, id + "_hold_drift", j.hold_drift_deg, "deg");
    report(name, id + "_largest_setpoint_step", j.largest_step_deg, "deg");
    EXPECT_LE(j.first_from_measured_deg, 0.5) << id;
    EXPECT_LE(j.hold_drift_deg, 0.5) << id << ": the new planner must hold where the arm is";
    // 0.5 x the rated velocity for one 10 ms cycle is about 1 deg.
    EXPECT_LE(j.largest_step_deg, 2.0) << id << ": the move did not start from the hold";
    EXPECT_NEAR(j.last_rad * kDegPerRad, goal_deg[joint], 0.1) << id << ": goal not reached";
  }
  // Information only: the controllers' error after the drives are enabled again (the
  // supervisor's following-error limit, 10 deg, is what the RUNNING check above holds it to).
  report(name, "largest_tracking_error_after_reset", tracking_after_reset_deg, "deg");
  EXPECT_NE(run.log("planner").find("holding where it is"), std::string::npos)
      << run.log("planner");
}

}  // namespace
}  // namespace mrac::test
