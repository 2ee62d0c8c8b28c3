// Every branch of the gateway's per-cycle drive decisions (docs/safety.md).
#include "mrac/gateway/stop_policy.hpp"

#include <gtest/gtest.h>

namespace mrac::gateway {
namespace {

using drive::DriveRequest;
using drive::DriveState;

constexpr std::int64_t kMs = 1'000'000;

CycleInput cycle(Mode mode, std::int64_t now_ns, bool commands = true, std::int16_t mv = 1200,
                 DriveState state = DriveState::kOperationEnabled) {
  CycleInput in;
  in.now_ns = now_ns;
  in.mode = mode;
  for (auto& j : in.joints) {
    j.command_arrived = commands;
    j.command_mv = mv;
    j.drive_state = state;
  }
  return in;
}

TEST(StopPolicy, RunningAppliesTheCommandsToEnabledDrives) {
  StopPolicy policy({});
  CycleOutput out;
  policy.step(cycle(Mode::kRun, 0), out);
  for (const auto& j : out.joints) {
    EXPECT_EQ(j.request, DriveRequest::kEnableOperation);
    EXPECT_EQ(j.voltage_mv, 1200);
    EXPECT_FALSE(j.late);
  }
}

TEST(StopPolicy, ADriveNotYetEnabledGetsNoVoltage) {
  StopPolicy policy({});
  CycleOutput out;
  policy.step(cycle(Mode::kRun, 0, true, 1200, DriveState::kSwitchedOn), out);
  EXPECT_EQ(out.joints[0].request, DriveRequest::kEnableOperation);
  EXPECT_EQ(out.joints[0].voltage_mv, 0);
  EXPECT_FALSE(out.joints[0].late) << "late only counts for an enabled drive";
}

TEST(StopPolicy, AFaultedDriveIsFaultResetAsRunningBegins) {
  StopPolicy policy({});
  CycleOutput out;
  policy.step(cycle(Mode::kRun, 0, true, 0, DriveState::kFault), out);
  EXPECT_EQ(out.joints[2].request, DriveRequest::kFaultReset);
}

// A drive that faults after it ran (an overcurrent mid-motion) is never reset and re-enabled
// by the gateway on its own: not while RUNNING, not during the stop that follows. Only a new
// RUNNING (after the operator's reset) resets it.
TEST(StopPolicy, ADriveThatFaultsAfterItRanStaysInFaultUntilTheNextRunning) {
  StopPolicy policy({});
  CycleOutput out;
  policy.step(cycle(Mode::kRun, 0), out);
  auto in = cycle(Mode::kRun, 10 * kMs);
  in.joints[2].drive_state = DriveState::kFault;
  policy.step(in, out);
  EXPECT_EQ(out.joints[2].request, DriveRequest::kDisableVoltage);
  EXPECT_EQ(out.joints[2].voltage_mv, 0);
  EXPECT_EQ(out.joints[1].request, DriveRequest::kEnableOperation) << "the others run on";
  for (const Mode stop : {Mode::kStopCat1, Mode::kStopCat2}) {
    in.mode = stop;
    in.now_ns += 10 * kMs;
    policy.step(in, out);
    EXPECT_NE(out.joints[2].request, DriveRequest::kFaultReset) << static_cast<int>(stop);
    EXPECT_NE(out.joints[2].request, DriveRequest::kEnableOperation) << static_cast<int>(stop);
  }
  in.mode = Mode::kHold;
  in.now_ns += 10 * kMs;
  policy.step(in, out);
  EXPECT_EQ(out.joints[2].request, DriveRequest::kFaultReset) << "held: reset, no enable";
  in.mode = Mode::kRun;
  in.now_ns += 10 * kMs;
  policy.step(in, out);
  EXPECT_EQ(out.joints[2].request, DriveRequest::kFaultReset) << "a new RUNNING resets it";
}

TEST(StopPolicy, LateCommandsAreSubstitutedThenTheControllerIsLost) {
  StopPolicy policy({.max_late_cycles = 2});
  CycleOutput out;
  policy.step(cycle(Mode::kRun, 0), out);
  auto in = cycle(Mode::kRun, 10 * kMs);
  in.joints[1].command_arrived = false;
  for (int late = 1; late <= 2; ++late) {
    policy.step(in, out);
    EXPECT_TRUE(out.joints[1].late);
    EXPECT_TRUE(out.joints[1].substituted) << "late " << late;
    EXPECT_EQ(out.joints[1].voltage_mv, 1200);
  }
  policy.step(in, out);
  EXPECT_EQ(out.joints[1].request, DriveRequest::kQuickStop);
  EXPECT_EQ(out.joints[1].voltage_mv, 0);
  EXPECT_TRUE(policy.controller_lost(1));
  EXPECT_EQ(out.joints[0].request, DriveRequest::kEnableOperation) << "the others run on";
  // The controller is back: the drive stays quick-stopped until the next RUNNING.
  in.joints[1].command_arrived = true;
  policy.step(in, out);
  EXPECT_EQ(out.joints[1].request, DriveRequest::kQuickStop);
  policy.step(cycle(Mode::kHold, 20 * kMs), out);
  policy.step(cycle(Mode::kRun, 30 * kMs), out);
  EXPECT_FALSE(policy.controller_lost(1));
  EXPECT_EQ(out.joints[1].request, DriveRequest::kEnableOperation);
}

TEST(StopPolicy, ALostDriveStopsEveryJointUntilTheNextRunning) {
  StopPolicy policy({});
  CycleOutput out;
  auto in = cycle(Mode::kRun, 0);
  in.joints[3].lost = true;
  policy.step(in, out);
  for (const auto& j : out.joints) {
    EXPECT_EQ(j.request, DriveRequest::kQuickStop);
  }
  in.joints[3].lost = false;
  policy.step(in, out);
  EXPECT_TRUE(policy.bus_fault());
  EXPECT_EQ(out.joints[0].request, DriveRequest::kQuickStop);
  policy.step(cycle(Mode::kStopCat1, 10 * kMs), out);
  policy.step(cycle(Mode::kRun, 20 * kMs), out);
  EXPECT_FALSE(policy.bus_fault());
  EXPECT_EQ(out.joints[0].request, DriveRequest::kEnableOperation);
}

TEST(StopPolicy, Category0DisablesAtOnce) {
  StopPolicy policy({});
  CycleOutput out;
  policy.step(cycle(Mode::kStopCat0, 0), out);
  for (const auto& j : out.joints) {
    EXPECT_EQ(j.request, DriveRequest::kDisableVoltage);
    EXPECT_EQ(j.voltage_mv, 0);
  }
}

TEST(StopPolicy, Category1FollowsUntilStillThenShutsDown) {
  StopPolicy policy({.still_velocity_rad_s = 0.01});
  CycleOutput out;
  auto moving = cycle(Mode::kStopCat1, 0);
  moving.joints[0].velocity_rad_s = 0.5;
  policy.step(moving, out);
  EXPECT_EQ(out.joints[0].request, DriveRequest::kEnableOperation);
  EXPECT_EQ(out.joints[0].voltage_mv, 1200);
  EXPECT_FALSE(policy.stop_done());
  policy.step(cycle(Mode::kStopCat1, 10 * kMs), out);  // every joint still
  EXPECT_TRUE(policy.stop_done());
  EXPECT_EQ(out.joints[0].request, DriveRequest::kShutdown);
  EXPECT_EQ(out.joints[0].voltage_mv, 0);
}

TEST(StopPolicy, Category1ShutsDownAfterItsTimeoutEvenWhileMoving) {
  StopPolicy policy({.stop_timeout_ns = 100 * kMs});
  CycleOutput out;
  auto moving = cycle(Mode::kStopCat1, 0);
  moving.joints[2].velocity_rad_s = -1.0;
  policy.step(moving, out);
  moving.now_ns = 150 * kMs;
  policy.step(moving, out);
  EXPECT_EQ(out.joints[2].request, DriveRequest::kShutdown);
}

TEST(StopPolicy, Category2KeepsFollowingWithPowerOn) {
  StopPolicy policy({});
  CycleOutput out;
  policy.step(cycle(Mode::kStopCat2, 0), out);
  policy.step(cycle(Mode::kStopCat2, 5'000 * kMs), out);
  EXPECT_EQ(out.joints[0].request, DriveRequest::kEnableOperation);
  EXPECT_EQ(out.joints[0].voltage_mv, 1200);
}

TEST(StopPolicy, NoSafetyQuickStopsEveryDrive) {
  StopPolicy policy({});
  CycleOutput out;
  policy.step(cycle(Mode::kNoSafety, 0), out);
  for (const auto& j : out.joints) {
    EXPECT_EQ(j.request, DriveRequest::kQuickStop);
    EXPECT_EQ(j.voltage_mv, 0);
  }
}

TEST(StopPolicy, HoldDisablesAndFaultResets) {
  StopPolicy policy({});
  CycleOutput out;
  auto in = cycle(Mode::kHold, 0);
  in.joints[1].drive_state = DriveState::kFault;
  policy.step(in, out);
  EXPECT_EQ(out.joints[0].request, DriveRequest::kDisableVoltage);
  EXPECT_EQ(out.joints[0].voltage_mv, 0);
  EXPECT_EQ(out.joints[1].request, DriveRequest::kFaultReset);
}

TEST(StopPolicy, ADriveIsLostOnALongGapOrAnOldHeartbeatOnlyOnceSeen) {
  EXPECT_FALSE(drive_lost(false, 100, 3, std::nullopt, 300 * kMs));
  EXPECT_FALSE(drive_lost(true, 3, 3, 100 * kMs, 300 * kMs));
  EXPECT_TRUE(drive_lost(true, 4, 3, 100 * kMs, 300 * kMs));
  EXPECT_TRUE(drive_lost(true, 0, 3, 301 * kMs, 300 * kMs));
  EXPECT_FALSE(drive_lost(true, 0, 3, std::nullopt, 300 * kMs));
}

}  // namespace
}  // namespace mrac::gateway
