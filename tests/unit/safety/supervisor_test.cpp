#include "mrac/safety/supervisor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace mrac::safety {
namespace {

constexpr std::int64_t kMs = 1'000'000;

SupervisorConfig config() {
  SupervisorConfig c;
  for (auto& l : c.limits) {
    l = {-2.0, 2.0, 3.0};
  }
  return c;
}

// Feeds one healthy cycle of every topic for every joint at `t`.
void healthy_cycle(Supervisor& s, std::int64_t t, std::uint8_t drive_state = 4,
                   double position_rad = 0.0) {
  for (int j = 1; j <= 4; ++j) {
    s.on_setpoint(j, position_rad, 0.0, 0.0, t);
    s.on_joint_state({j, 1, position_rad, 0.0, 0.0, drive_state, drive_state == 4}, t);
    s.on_command(j, 0.5, false, t);
  }
  s.tick(t);
}

TEST(Supervisor, StartsInInitAndRunsWhenEveryProcessIsAlive) {
  Supervisor s(config());
  EXPECT_EQ(s.verdict().state, SafetyStateId::kInit);
  s.tick(0);
  EXPECT_EQ(s.verdict().state, SafetyStateId::kInit);
  healthy_cycle(s, 10 * kMs);  // INIT -> READY
  EXPECT_EQ(s.verdict().state, SafetyStateId::kReady);
  healthy_cycle(s, 20 * kMs);  // READY -> RUNNING (auto_run)
  EXPECT_EQ(s.verdict().state, SafetyStateId::kRunning);
}

TEST(Supervisor, StaysReadyWithoutAutoRun) {
  auto c = config();
  c.auto_run = false;
  Supervisor s(c);
  healthy_cycle(s, 10 * kMs);
  healthy_cycle(s, 20 * kMs);
  EXPECT_EQ(s.verdict().state, SafetyStateId::kReady);
}

Supervisor running() {
  Supervisor s(config());
  healthy_cycle(s, 10 * kMs);
  healthy_cycle(s, 20 * kMs);
  return s;
}

TEST(Supervisor, SilentControllerFaultsNamingTheJoint) {
  auto s = running();
  std::int64_t t = 20 * kMs;
  for (int i = 0; i < 10; ++i) {
    t += 10 * kMs;
    for (int j = 1; j <= 4; ++j) {
      s.on_setpoint(j, 0, 0, 0, t);
      s.on_joint_state({j, 1, 0, 0, 0, 4, true}, t);
      if (j != 3) {
        s.on_command(j, 0.1, false, t);
      }
    }
    s.tick(t);
  }
  EXPECT_EQ(s.verdict().state, SafetyStateId::kFault);
  EXPECT_EQ(s.verdict().reason, Reason::kControllerSilent);
  EXPECT_EQ(s.verdict().offending_joint, 3);
  EXPECT_EQ(s.verdict().category, StopCategory::kCat1);
}

TEST(Supervisor, SilentGatewayAndPlannerAreNamed) {
  auto s = running();
  s.tick(200 * kMs);
  EXPECT_EQ(s.verdict().reason, Reason::kGatewaySilent);

  auto p = running();
  const std::int64_t t = 100 * kMs;
  for (int j = 1; j <= 4; ++j) {
    p.on_joint_state({j, 1, 0, 0, 0, 4, true}, t);
    p.on_command(j, 0.1, false, t);
  }
  p.tick(t);
  EXPECT_EQ(p.verdict().reason, Reason::kPlannerSilent);
}

TEST(Supervisor, LimitsFollowingErrorAndNonFiniteFault) {
  auto a = running();
  a.on_joint_state({2, 2, 2.5, 0, 0, 4, true}, 25 * kMs);
  EXPECT_EQ(a.verdict().reason, Reason::kPositionLimit);
  EXPECT_EQ(a.verdict().offending_joint, 2);

  auto b = running();
  b.on_joint_state({1, 2, 0.0, -3.5, 0, 4, true}, 25 * kMs);
  EXPECT_EQ(b.verdict().reason, Reason::kVelocityLimit);

  auto c = running();
  c.on_joint_state({4, 2, 0.2, 0.0, 0, 4, true}, 25 * kMs);  // setpoint is 0: 0.2 rad > 5 deg
  EXPECT_EQ(c.verdict().reason, Reason::kFollowingError);
  EXPECT_EQ(c.verdict().offending_joint, 4);

  auto d = running();
  d.on_setpoint(1, std::numeric_limits<double>::quiet_NaN(), 0, 0, 25 * kMs);
  EXPECT_EQ(d.verdict().state, SafetyStateId::kFault);
  EXPECT_EQ(d.verdict().reason, Reason::kNonFinite);
}

TEST(Supervisor, ADriveLostOnTheBusFaultsOnlyAfterItWasSeen) {
  Supervisor fresh(config());
  fresh.on_joint_state({2, 1, 0, 0, 0, 255, false}, 5 * kMs);  // not seen yet: no fault
  EXPECT_EQ(fresh.verdict().state, SafetyStateId::kInit);
  auto s = running();
  s.on_joint_state({2, 3, 0, 0, 0, 255, false}, 25 * kMs);
  EXPECT_EQ(s.verdict().state, SafetyStateId::kFault);
  EXPECT_EQ(s.verdict().reason, Reason::kBusFault);
  EXPECT_EQ(s.verdict().offending_joint, 2);
}

TEST(Supervisor, LongSaturationFaults) {
  auto s = running();
  std::int64_t t = 20 * kMs;
  for (int i = 0; i < 250; ++i) {
    t += 10 * kMs;
    for (int j = 1; j <= 4; ++j) {
      s.on_setpoint(j, 0, 0, 0, t);
      s.on_joint_state({j, 1, 0, 0, 0, 4, true}, t);
      s.on_command(j, j == 2 ? 5.0 : 0.1, j == 2, t);
    }
    s.tick(t);
  }
  EXPECT_EQ(s.verdict().reason, Reason::kSaturation);
  EXPECT_EQ(s.verdict().offending_joint, 2);
}

TEST(Supervisor, FaultIsLatchedUntilResetAndKeepsTheFirstCause) {
  auto s = running();
  s.on_drive_fault(3, 0x2310, 25 * kMs);
  s.on_joint_state({1, 2, 9.0, 0, 0, 4, true}, 26 * kMs);
  EXPECT_EQ(s.verdict().reason, Reason::kDriveFault);
  EXPECT_EQ(s.verdict().offending_joint, 3);
  EXPECT_NE(s.verdict().text.find("0x2310"), std::string::npos);
  healthy_cycle(s, 30 * kMs, 1);
  EXPECT_EQ(s.verdict().state, SafetyStateId::kFault);
  s.request_reset(35 * kMs);
  EXPECT_EQ(s.verdict().state, SafetyStateId::kReady);
  healthy_cycle(s, 40 * kMs);
  EXPECT_EQ(s.verdict().state, SafetyStateId::kRunning);
}

TEST(Supervisor, CommandedStopGoesToStoppedWhenDrivesAreDisabled) {
  auto s = running();
  s.request_stop(StopCategory::kCat1, 25 * kMs);
  EXPECT_EQ(s.verdict().state, SafetyStateId::kStopping);
  EXPECT_EQ(s.verdict().category, StopCategory::kCat1);
  healthy_cycle(s, 30 * kMs, 4);
  EXPECT_EQ(s.verdict().state, SafetyStateId::kStopping);
  healthy_cycle(s, 40 * kMs, 1);  // switch on disabled: brakes on
  EXPECT_EQ(s.verdict().state, SafetyStateId::kStopped);
  healthy_cycle(s, 50 * kMs, 1);
  EXPECT_EQ(s.verdict().state, SafetyStateId::kStopped);  // latched until reset
}

TEST(Supervisor, StopTimesOutIntoStopped) {
  auto s = running();
  s.request_stop(StopCategory::kCat2, 25 * kMs);
  std::int64_t t = 25 * kMs;
  while (t < 25 * kMs + 3100 * kMs) {
    t += 10 * kMs;
    healthy_cycle(s, t, 4);
  }
  EXPECT_EQ(s.verdict().state, SafetyStateId::kStopped);
}

TEST(Supervisor, ChangesCountEveryTransition) {
  Supervisor s(config());
  const auto before = s.changes();
  healthy_cycle(s, 10 * kMs);
  healthy_cycle(s, 20 * kMs);
  EXPECT_EQ(s.changes(), before + 2);
}

TEST(Supervisor, ADriveThatLeavesOperationEnabledWhileRunningFaults) {
  auto s = running();
  healthy_cycle(s, 30 * kMs);  // every drive seen enabled in this RUNNING
  s.on_joint_state({2, 2, 0, 0, 0, 2 /* switched on */, false}, 40 * kMs);
  EXPECT_EQ(s.verdict().state, SafetyStateId::kFault);
  EXPECT_EQ(s.verdict().reason, Reason::kDriveLeftOperation);
  EXPECT_EQ(s.verdict().offending_joint, 2);
}

TEST(Supervisor, ADriveTheGatewayStoppedForLateCommandsIsASilentController) {
  auto s = running();
  healthy_cycle(s, 30 * kMs);
  JointStateInput in{3, 2, 0, 0, 0, 1 /* switch on disabled: the ramp already ended */, false};
  in.controller_lost = true;
  s.on_joint_state(in, 40 * kMs);
  EXPECT_EQ(s.verdict().reason, Reason::kControllerSilent);
  EXPECT_EQ(s.verdict().offending_joint, 3);
}

TEST(Supervisor, ADriveNotYetEnabledAfterRunningStartsIsNotAFault) {
  auto s = running();
  healthy_cycle(s, 30 * kMs, 2 /* switched on: not enabled yet */);
  EXPECT_EQ(s.verdict().state, SafetyStateId::kRunning);
}

TEST(Supervisor, TheFollowingErrorIsCheckedPerJointWhileAnotherDriveIsDisabled) {
  auto s = running();
  for (int j = 1; j <= 4; ++j) {
    s.on_setpoint(j, 0.0, 0.0, 0.0, 30 * kMs);
  }
  // Joint 1 far off its setpoint while "not all drives enabled" (flag bit 1 clear).
  s.on_joint_state({1, 2, 0.5, 0, 0, 4, false}, 30 * kMs);
  EXPECT_EQ(s.verdict().reason, Reason::kFollowingError);
  EXPECT_EQ(s.verdict().offending_joint, 1);
}

TEST(Supervisor, StartsStoppedWhenTheGatewayAlreadyHoldsAStop) {
  Supervisor s(config());
  s.on_gateway_latch({.latched = true}, 5 * kMs);
  EXPECT_EQ(s.verdict().state, SafetyStateId::kStopped);
  EXPECT_EQ(s.verdict().reason, Reason::kSupervisorRestarted);
  healthy_cycle(s, 10 * kMs);
  healthy_cycle(s, 20 * kMs);
  EXPECT_EQ(s.verdict().state, SafetyStateId::kStopped) << "RUNNING without a reset";
  s.request_reset(30 * kMs);
  healthy_cycle(s, 40 * kMs);
  EXPECT_EQ(s.verdict().state, SafetyStateId::kRunning);
}

TEST(Supervisor, AFreshSystemWithAnUnlatchedGatewayRuns) {
  Supervisor s(config());
  s.on_gateway_latch({.latched = false}, 5 * kMs);
  healthy_cycle(s, 10 * kMs);
  healthy_cycle(s, 20 * kMs);
  EXPECT_EQ(s.verdict().state, SafetyStateId::kRunning);
  // Later reports of a latched gateway (after a reset) are not a restart.
  s.on_gateway_latch({.latched = true}, 25 * kMs);
  EXPECT_EQ(s.verdict().state, SafetyStateId::kRunning);
}

TEST(Supervisor, TheGatewaysOwnFaultIsAFaultWithItsCode) {
  auto s = running();
  s.on_gateway_latch({.latched = true, .fault = Reason::kSecondController, .joint = 3}, 30 * kMs);
  EXPECT_EQ(s.verdict().state, SafetyStateId::kFault);
  EXPECT_EQ(s.verdict().reason, Reason::kSecondController);
  EXPECT_EQ(s.verdict().offending_joint, 3);
}

TEST(Supervisor, AGatewayThatStaysLatchedWhileRunningIsAFaultAfterTheGrace) {
  auto s = running();
  s.on_gateway_latch({.latched = false}, 21 * kMs);
  s.on_gateway_latch({.latched = true}, 100 * kMs);
  healthy_cycle(s, 110 * kMs);
  EXPECT_EQ(s.verdict().state, SafetyStateId::kRunning) << "within the grace";
  s.on_gateway_latch({.latched = true}, 700 * kMs);
  EXPECT_EQ(s.verdict().state, SafetyStateId::kFault);
  EXPECT_EQ(s.verdict().reason, Reason::kGatewayStopped);
}

TEST(Supervisor, AGatewayFaultReportedJustAfterAResetIsTheOldOne) {
  auto s = running();
  s.request_stop(StopCategory::kCat1, 30 * kMs);
  healthy_cycle(s, 40 * kMs, 2);  // drives disabled: STOPPED
  ASSERT_EQ(s.verdict().state, SafetyStateId::kStopped);
  s.request_reset(50 * kMs);
  s.on_gateway_latch({.latched = true, .fault = Reason::kForeignSafetyWriter}, 60 * kMs);
  EXPECT_NE(s.verdict().state, SafetyStateId::kFault);
}

}  // namespace
}  // namespace mrac::safety
