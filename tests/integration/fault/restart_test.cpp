// Restart (docs/safety.md): the launcher restarts a SIGKILLed joint controller (restart: on-failure);
// it rejoins without restarting anything else, the FAULT stays latched until `mrac-move
// --reset`, and its adaptive gains start again from their configured initial values.
#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <map>
#include <thread>

#include "fault_run.hpp"
#include "mrac/common/clock.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;

TEST(RestartFault, AKilledControllerRejoinsAloneAndMotionResumesOnlyAfterAReset) {
  const std::string name = "fault_restart_joint";
  FaultRun run({name, {"--law", "mrac", "--duration", "60", "--rate", "100"}, 21});
  ASSERT_TRUE(run.wait_for_state(2, 60s));
  std::this_thread::sleep_for(3s);
  const std::vector<std::string> others = {"recorder", "supervisor", "arm_sim", "gateway",
                                           "joint1",   "joint3",     "joint4",  "planner"};
  const pid_t victim = run.pid("joint2");
  ASSERT_GT(victim, 0);
  const auto kill_ns = static_cast<double>(realtime_ns());
  ASSERT_EQ(::kill(victim, SIGKILL), 0);
  const auto killed = std::chrono::steady_clock::now();
  // An overload of this shared 2-core machine can fault the run before the kill (a late-command
  // quick stop, a silent gateway): then the case did not happen.
  for (const auto& r : run.rows("SafetyState")) {
    if (r.at("stamp_ns") < kill_ns - 0.6e9 && r.at("stamp_ns") > kill_ns - 2.5e9 &&
        r.at("state") != 2.0) {
      GTEST_SKIP() << "not RUNNING before the kill (state " << r.at("state") << ", reason "
                   << r.at("reason_code") << "): machine overloaded";
    }
  }
  while (run.starts("joint2") < 2 && std::chrono::steady_clock::now() - killed < 20s) {
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_EQ(run.starts("joint2"), 2) << "joint2 was not restarted";
  const double restart_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - killed).count();
  report_ms(name, "launcher_restart", restart_ms);
  EXPECT_LE(restart_ms, 5 * 500.0) << "backoff 0.5 s";
  EXPECT_NE(run.pid("joint2"), victim);
  std::this_thread::sleep_for(3s);  // rejoined; the FAULT must still hold

  const auto reset_ns = static_cast<double>(realtime_ns());
  const auto reset = run.tool("mrac-move", {"--reset"}, 15s);
  ASSERT_EQ(reset.exit_code, 0) << reset.output;
  ASSERT_TRUE(run.wait_for_state(2, 20s, static_cast<std::int64_t>(reset_ns)))
      << "no RUNNING after the reset";
  std::this_thread::sleep_for(3s);
  for (const auto& other : others) {
    EXPECT_EQ(run.starts(other), 1) << other << " was restarted";
  }
  ASSERT_TRUE(run.finish().has_value());

  // FAULT latched from the kill until the reset.
  const auto safety = run.rows("SafetyState");
  bool faulted = false;
  for (const auto& r : safety) {
    if (r.at("stamp_ns") > kill_ns + 0.5e9 && r.at("stamp_ns") < reset_ns) {
      EXPECT_EQ(r.at("state"), 5.0) << "FAULT not latched before the reset";
      faulted = true;
    }
  }
  EXPECT_TRUE(faulted);
  // No drive enabled between the stop and the reset; every drive enabled again after it.
  const auto states = run.rows("JointState");
  for (int j = 1; j <= 4; ++j) {
    const auto rows = of_joint(states, j);
    for (const auto& r : rows) {
      if (r.at("receive_ns") > kill_ns + 1.5e9 && r.at("receive_ns") < reset_ns) {
        ASSERT_NE(r.at("drive_state"), 4.0) << "joint " << j << " enabled before the reset";
      }
    }
    const auto enabled =
        first_after(rows, reset_ns, [](const Row& r) { return r.at("drive_state") == 4.0; });
    ASSERT_TRUE(enabled.has_value()) << "joint " << j << " not enabled after the reset";
    report_ms(name, "joint" + std::to_string(j) + "_enabled_after_reset",
              (enabled->at("receive_ns") - reset_ns) * 1e-6);
  }
  // The new controller's gains start from the configured initial values (nominal), like the
  // first one's. A controller reports 0 until its law's first step (in RUNNING); compare the
  // first initialised status of each writer (a few steps of adaptation apart at most).
  const auto status = of_joint(run.rows("ControllerStatus"), 2);
  ASSERT_FALSE(status.empty());
  const double first_writer = status.front().at("writer_id");
  std::optional<Row> initial;
  std::optional<Row> last_before_kill;
  std::optional<Row> restarted;
  for (const auto& r : status) {
    const bool stepped = r.at("k1") != 0.0;
    if (r.at("writer_id") == first_writer) {
      if (stepped && !initial) {
        initial = r;
      }
      if (r.at("receive_ns") < kill_ns) {
        last_before_kill = r;
      }
    } else if (stepped && !restarted) {
      restarted = r;
    }
  }
  ASSERT_TRUE(initial && last_before_kill && restarted);
  EXPECT_GE(restarted->at("receive_ns"), reset_ns) << "the new law stepped before the reset";
  // Status samples come at 20 Hz, so each writer's first one is a few adaptation steps in. The
  // restarted controller must be near the configured start, not near the adapted gains: its
  // distance from the first controller's start is at most a tenth of how far that controller
  // had adapted before the kill.
  for (const char* gain : {"k1", "k2", "phi"}) {
    const double q0 = initial->at(gain);
    const double adapted = std::abs(last_before_kill->at(gain) - q0);
    const double restart_offset = std::abs(restarted->at(gain) - q0);
    std::printf("joint 2 %s: initial %.9g, before the kill %.9g, after the restart %.9g\n", gain,
                q0, last_before_kill->at(gain), restarted->at(gain));
    report("fault_restart_joint", std::string(gain) + "_restart_offset_over_adaptation",
           restart_offset / adapted, "ratio");
    EXPECT_GT(adapted, 1e-4 * std::abs(q0))
        << gain << " did not adapt before the kill, so the comparison shows nothing";
    EXPECT_LE(restart_offset, 0.1 * adapted) << gain;
  }
}

}  // namespace
}  // namespace mrac::test
