// Silence in lock-step (docs/safety.md, "Silence in lock-step"): counted in the gateway's
// cycles, with a wall-clock backstop for a writer the cycle waits for. Every number is a
// hand-checked count: silence_cycles 10, backstop 2 s.
#include <gtest/gtest.h>

#include "mrac/safety/supervisor.hpp"

namespace mrac::safety {
namespace {

constexpr std::int64_t kMs = 1'000'000;

SupervisorConfig lockstep_config() {
  SupervisorConfig c;
  for (auto& l : c.limits) {
    l = {-2.0, 2.0, 3.0};
  }
  c.lockstep = true;
  c.silence_cycles = 10;
  c.lockstep_backstop_ns = 2000 * kMs;
  return c;
}

// One lock-step cycle `seq` at `t`: JointState seq of every joint, the planner's setpoint for
// seq + 1, and each controller's command for seq, except from `silent_joint` (0: none).
void cycle(Supervisor& s, std::uint64_t seq, std::int64_t t, int silent_joint = 0) {
  for (int j = 1; j <= 4; ++j) {
    s.on_joint_state({j, seq, 0.0, 0.0, 0.0, 4, true}, t);
    s.on_setpoint(j, 0.0, 0.0, 0.0, t, seq + 1);
    if (j != silent_joint) {
      s.on_command(j, 0.5, false, t, seq);
    }
  }
  s.tick(t);
}

// RUNNING after cycles 1 and 2 at t = 10 and 20 ms.
Supervisor running_lockstep() {
  Supervisor s(lockstep_config());
  cycle(s, 1, 10 * kMs);
  cycle(s, 2, 20 * kMs);
  return s;
}

TEST(SupervisorLockStep, ACycleSlowerThanTheRealTimeSilenceBoundIsNotASilence) {
  auto s = running_lockstep();
  ASSERT_EQ(s.verdict().state, SafetyStateId::kRunning);
  // Cycle 3 comes 131 ms after cycle 2 (measured at load ~12), cycle 4 after 1.9 s: in real
  // time both would be silences (100 ms); in lock-step nobody fell behind.
  s.tick(150 * kMs);
  cycle(s, 3, 151 * kMs);
  s.tick(2000 * kMs);
  cycle(s, 4, 2051 * kMs);
  EXPECT_EQ(s.verdict().state, SafetyStateId::kRunning) << s.verdict().text;
}

TEST(SupervisorLockStep, TheSameSlowCycleInRealTimeIsStillASilence) {
  auto c = lockstep_config();
  c.lockstep = false;  // silence_timeout_ns: 50 ms
  Supervisor s(c);
  cycle(s, 1, 10 * kMs);
  cycle(s, 2, 20 * kMs);
  ASSERT_EQ(s.verdict().state, SafetyStateId::kRunning);
  s.tick(151 * kMs);
  EXPECT_EQ(s.verdict().state, SafetyStateId::kFault);
  EXPECT_EQ(s.verdict().reason, Reason::kGatewaySilent);
}

TEST(SupervisorLockStep, AControllerTenCyclesBehindIsStillAliveElevenIsSilent) {
  auto s = running_lockstep();  // joint 3's last command: cycle 2
  std::int64_t t = 20 * kMs;
  for (std::uint64_t seq = 3; seq <= 12; ++seq) {  // cycle 12: joint 3 is 10 cycles behind
    t += kMs;
    cycle(s, seq, t, 3);
  }
  EXPECT_EQ(s.verdict().state, SafetyStateId::kRunning) << s.verdict().text;
  cycle(s, 13, t + kMs, 3);  // 11 behind
  EXPECT_EQ(s.verdict().state, SafetyStateId::kFault);
  EXPECT_EQ(s.verdict().reason, Reason::kControllerSilent);
  EXPECT_EQ(s.verdict().offending_joint, 3);
}

TEST(SupervisorLockStep, AControllerTheCycleWaitsForIsSilentAfterTheBackstop) {
  auto s = running_lockstep();
  // Cycle 3 opens at 30 ms; joint 2 never answers it. The gateway re-sends JointState 3 of
  // joint 2 every 50 ms; the other joints answered cycle 3 and stay alive however long.
  cycle(s, 3, 30 * kMs, 2);
  for (std::int64_t t = 80 * kMs; t <= 1980 * kMs; t += 50 * kMs) {
    s.on_joint_state({2, 3, 0.0, 0.0, 0.0, 4, true}, t);
    s.tick(t);
  }
  // Joint 2's last command (cycle 2) came at 20 ms: 2000 ms later is not yet over the backstop.
  s.tick(2020 * kMs);
  EXPECT_EQ(s.verdict().state, SafetyStateId::kRunning) << s.verdict().text;
  s.tick(2021 * kMs);
  EXPECT_EQ(s.verdict().state, SafetyStateId::kFault);
  EXPECT_EQ(s.verdict().reason, Reason::kControllerSilent);
  EXPECT_EQ(s.verdict().offending_joint, 2);
}

TEST(SupervisorLockStep, ADeadGatewayIsSilentAfterTheBackstop) {
  auto s = running_lockstep();  // the last JointState at 20 ms
  s.tick(2020 * kMs);
  EXPECT_EQ(s.verdict().state, SafetyStateId::kRunning) << s.verdict().text;
  s.tick(2021 * kMs);
  EXPECT_EQ(s.verdict().state, SafetyStateId::kFault);
  EXPECT_EQ(s.verdict().reason, Reason::kGatewaySilent);
}

TEST(SupervisorLockStep, AJointWhoseJointStateLagsElevenCyclesIsAGatewaySilence) {
  auto s = running_lockstep();
  std::int64_t t = 20 * kMs;
  for (std::uint64_t seq = 3; seq <= 13; ++seq) {  // joint 4's JointState stays at cycle 2
    t += kMs;
    for (int j = 1; j <= 4; ++j) {
      if (j != 4) {
        s.on_joint_state({j, seq, 0.0, 0.0, 0.0, 4, true}, t);
      }
      s.on_setpoint(j, 0.0, 0.0, 0.0, t, seq + 1);
      s.on_command(j, 0.5, false, t, seq);
    }
    s.tick(t);
    if (seq == 12) {
      EXPECT_EQ(s.verdict().state, SafetyStateId::kRunning) << "10 behind: " << s.verdict().text;
    }
  }
  EXPECT_EQ(s.verdict().state, SafetyStateId::kFault);
  EXPECT_EQ(s.verdict().reason, Reason::kGatewaySilent);
}

TEST(SupervisorLockStep, APlannerThatStopsWritingIsSilentAfterTheBackstop) {
  auto s = running_lockstep();  // the newest setpoint is for cycle 3, written at 20 ms
  // Cycle 3 is answered; cycle 4 waits for its setpoint, which never comes.
  for (int j = 1; j <= 4; ++j) {
    s.on_joint_state({j, 3, 0.0, 0.0, 0.0, 4, true}, 30 * kMs);
    s.on_command(j, 0.5, false, 30 * kMs, 3);
    s.on_joint_state({j, 4, 0.0, 0.0, 0.0, 4, true}, 40 * kMs);
  }
  s.tick(2020 * kMs);
  EXPECT_EQ(s.verdict().state, SafetyStateId::kRunning) << s.verdict().text;
  s.tick(2021 * kMs);
  EXPECT_EQ(s.verdict().state, SafetyStateId::kFault);
  // Every controller is behind too (no command for cycle 4), but since 30 ms: 2021 ms is
  // not over their backstop yet; the planner's last setpoint came at 20 ms.
  EXPECT_EQ(s.verdict().reason, Reason::kPlannerSilent);
}

TEST(SupervisorLockStep, NothingIsAliveBeforeItsFirstSample) {
  Supervisor s(lockstep_config());
  for (int j = 1; j <= 4; ++j) {
    s.on_joint_state({j, 1, 0.0, 0.0, 0.0, 4, true}, 10 * kMs);
    s.on_setpoint(j, 0.0, 0.0, 0.0, 10 * kMs, 2);
  }
  s.tick(10 * kMs);
  EXPECT_EQ(s.verdict().state, SafetyStateId::kInit) << "no command yet";
}

}  // namespace
}  // namespace mrac::safety
