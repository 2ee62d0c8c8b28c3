// SimulatedDrive: heartbeat consumer and its 0x6007 reaction, quick stop, brake and faults.
#include <gtest/gtest.h>

#include <cstdint>

#include "drive_fixture.hpp"
#include "frame_helpers.hpp"
#include "mrac/drive_sim/simulated_drive.hpp"

namespace mrac::drive {
namespace {

using test::DriveTest;
using test::emcy_codes;
using test::frame;
using test::kMs;

constexpr std::uint32_t kConsumeMaster150ms = (0x7FU << 16U) | 150U;

class HeartbeatConsumerTest : public DriveTest {
 protected:
  // Master heartbeats every 50 ms from 1000 ms to 2000 ms, ticks every 1 ms until `end_ms`;
  // returns the first tick (ms) at which the drive left Operation enabled, or -1.
  std::int64_t run_until(std::int64_t end_ms) {
    std::int64_t left_at = -1;
    for (std::int64_t t = 0; t <= end_ms; ++t) {
      if (t >= 1000 && t <= 2000 && t % 50 == 0) {
        send(encode_heartbeat(kMasterNodeId, NmtState::kOperational), t * kMs);
      }
      drive().tick(t * kMs);
      const auto frames = take();
      sent_.insert(sent_.end(), frames.begin(), frames.end());
      if (left_at < 0 && drive().state() != DriveState::kOperationEnabled) {
        left_at = t;
      }
    }
    return left_at;
  }

  std::vector<CanFrame> sent_;  // what the drive sent during run_until()
};

TEST_F(HeartbeatConsumerTest, OffUntilWrittenThenArmedByFirstHeartbeat) {
  enable(2000);
  for (std::int64_t t = 0; t <= 3000; t += 10) {
    send(encode_heartbeat(kMasterNodeId, NmtState::kOperational), t * kMs);
    drive().tick(t * kMs);
    take();
  }
  EXPECT_FALSE(drive().heartbeat_monitoring());  // 0x1016 is 0
  EXPECT_EQ(drive().state(), DriveState::kOperationEnabled);

  EXPECT_EQ(download(0x1016, 1, kConsumeMaster150ms, 4, 3000 * kMs).type,
            SdoResponseType::kDownloadAck);
  for (std::int64_t t = 3000; t <= 9000; t += 10) {
    drive().tick(t * kMs);
    take();
  }
  EXPECT_FALSE(drive().heartbeat_monitoring());  // no heartbeat yet: not started
  EXPECT_EQ(drive().state(), DriveState::kOperationEnabled);
  send(encode_heartbeat(kMasterNodeId, NmtState::kOperational), 9000 * kMs);
  EXPECT_TRUE(drive().heartbeat_monitoring());
}

TEST_F(HeartbeatConsumerTest, OtherNodesHeartbeatsDoNotFeedIt) {
  ASSERT_EQ(download(0x1016, 1, kConsumeMaster150ms, 4).type, SdoResponseType::kDownloadAck);
  EXPECT_EQ(send(encode_heartbeat(3, NmtState::kOperational)), RxResult::kIgnored);
  EXPECT_FALSE(drive().heartbeat_monitoring());
  EXPECT_EQ(send(frame(0x77F, {0x05, 0x00})), RxResult::kWrongDlc);
  EXPECT_EQ(send(frame(0x77F, {0x06})), RxResult::kBadContent);
  EXPECT_FALSE(drive().heartbeat_monitoring());
}

TEST_F(HeartbeatConsumerTest, TripsAtConsumerTimeWithQuickStop) {
  enable(2000);
  ASSERT_EQ(download(0x1016, 1, kConsumeMaster150ms, 4).type, SdoResponseType::kDownloadAck);

  const std::int64_t left_at = run_until(2400);

  EXPECT_EQ(left_at, 2150);                                   // last heartbeat at 2000 ms + 150 ms
  EXPECT_EQ(drive().state(), DriveState::kSwitchOnDisabled);  // ramp 2 V at 50 V/s: 40 ms
  EXPECT_EQ(emcy_codes(sent_), std::vector<std::uint16_t>{emcy::kHeartbeatError});
  EXPECT_NE(drive().error_register() & error_register::kCommunication, 0);
}

// The arm simulator sleeps until next_timer_ns() (docs/performance.md): a tick before it has
// nothing to do, a tick at it does the work.
TEST_F(HeartbeatConsumerTest, NextTimerIsTheHeartbeatTheConsumerTimeoutOrNowDuringARamp) {
  enable(2000);  // booted at 0: the next heartbeat is due at 100 ms
  EXPECT_EQ(drive().next_timer_ns(1 * kMs), 100 * kMs);
  drive().tick(99 * kMs);
  EXPECT_TRUE(take().empty());
  drive().tick(100 * kMs);
  EXPECT_EQ(take().size(), 1u);
  EXPECT_EQ(drive().next_timer_ns(100 * kMs), 200 * kMs);

  ASSERT_EQ(download(0x1017, 0, 0, 2, 110 * kMs).type, SdoResponseType::kDownloadAck);
  EXPECT_EQ(drive().next_timer_ns(110 * kMs), INT64_MAX);  // producer off, consumer not armed
  ASSERT_EQ(download(0x1016, 1, kConsumeMaster150ms, 4, 110 * kMs).type,
            SdoResponseType::kDownloadAck);
  send(encode_heartbeat(kMasterNodeId, NmtState::kOperational), 120 * kMs);
  EXPECT_EQ(drive().next_timer_ns(121 * kMs), 270 * kMs);  // the consumer timeout
  drive().tick(269 * kMs);
  EXPECT_EQ(drive().state(), DriveState::kOperationEnabled);

  drive().tick(270 * kMs);  // timeout: 0x6007 = quick stop, the ramp runs
  ASSERT_EQ(drive().state(), DriveState::kQuickStopActive);
  EXPECT_EQ(drive().next_timer_ns(271 * kMs), 271 * kMs);  // every tick has work
}

struct ReactionCase {
  AbortConnectionOption option;
  DriveState state_after_trip;
  bool brake_after_trip;
};

class AbortConnectionTest : public HeartbeatConsumerTest,
                            public ::testing::WithParamInterface<ReactionCase> {};

TEST_P(AbortConnectionTest, ReactsPer0x6007) {
  const ReactionCase& c = GetParam();
  enable(2000);
  ASSERT_EQ(download(0x6007, 0, static_cast<std::uint32_t>(c.option), 2).type,
            SdoResponseType::kDownloadAck);
  ASSERT_EQ(download(0x1016, 1, kConsumeMaster150ms, 4).type, SdoResponseType::kDownloadAck);

  run_until(2149);
  EXPECT_EQ(drive().state(), DriveState::kOperationEnabled);
  EXPECT_TRUE(emcy_codes(sent_).empty());
  drive().tick(2150 * kMs);

  EXPECT_EQ(drive().state(), c.state_after_trip);
  EXPECT_EQ(drive().brake_engaged(), c.brake_after_trip);
  const auto codes = emcy_codes(take());
  ASSERT_EQ(codes.size(), 1u);
  EXPECT_EQ(codes[0], emcy::kHeartbeatError);
  EXPECT_FALSE(drive().heartbeat_monitoring());
}

INSTANTIATE_TEST_SUITE_P(
    EveryOption, AbortConnectionTest,
    ::testing::Values(
        ReactionCase{AbortConnectionOption::kNoAction, DriveState::kOperationEnabled, false},
        ReactionCase{AbortConnectionOption::kFault, DriveState::kFault, true},
        ReactionCase{AbortConnectionOption::kDisableVoltage, DriveState::kSwitchOnDisabled, true},
        ReactionCase{AbortConnectionOption::kQuickStop, DriveState::kQuickStopActive, false}));

TEST_F(HeartbeatConsumerTest, ReturningHeartbeatClearsTheCommunicationError) {
  enable(0);
  ASSERT_EQ(download(0x6007, 0, 0, 2).type, SdoResponseType::kDownloadAck);
  ASSERT_EQ(download(0x1016, 1, kConsumeMaster150ms, 4).type, SdoResponseType::kDownloadAck);
  run_until(2200);
  EXPECT_NE(drive().statusword() & statusword::kWarning, 0);

  send(encode_heartbeat(kMasterNodeId, NmtState::kOperational), 2300 * kMs);

  EXPECT_EQ(drive().error_register(), 0);
  EXPECT_EQ(emcy_codes(take()), std::vector<std::uint16_t>{emcy::kErrorReset});
  EXPECT_TRUE(drive().heartbeat_monitoring());
}

TEST_F(DriveTest, NmtStopAppliesTheAbortConnectionOption) {
  enable(2000);
  send(encode_nmt(NmtCommand::kStop, 2), 0);
  EXPECT_EQ(drive().state(), DriveState::kQuickStopActive);
}

class QuickStopTest : public DriveTest {
 protected:
  void quick_stop_from(std::int16_t voltage_mv, QuickStopOption option) {
    ASSERT_EQ(download(0x605A, 0, static_cast<std::uint32_t>(option), 2).type,
              SdoResponseType::kDownloadAck);
    enable(voltage_mv);
    rpdo(0x0002, voltage_mv, 1000 * kMs);
  }
};

TEST_F(QuickStopTest, RampsToZeroAtTheQuickStopRateThenDisables) {
  quick_stop_from(5000, QuickStopOption::kQuickStopRamp);
  EXPECT_EQ(drive().state(), DriveState::kQuickStopActive);
  EXPECT_DOUBLE_EQ(drive().voltage_v(), 5.0);
  EXPECT_FALSE(drive().brake_engaged());  // Cat 1: the motor brakes the joint first

  drive().tick(1020 * kMs);
  EXPECT_NEAR(drive().voltage_v(), 4.0, 1e-12);
  drive().tick(1050 * kMs);
  EXPECT_NEAR(drive().voltage_v(), 2.5, 1e-12);
  rpdo(0x000F, 5000, 1060 * kMs);  // option 2: transition 16 does not exist
  EXPECT_EQ(drive().state(), DriveState::kQuickStopActive);
  drive().tick(1099 * kMs);
  EXPECT_NEAR(drive().voltage_v(), 0.05, 1e-9);
  drive().tick(1100 * kMs);

  EXPECT_EQ(drive().voltage_v(), 0.0);
  EXPECT_EQ(drive().state(), DriveState::kSwitchOnDisabled);
  EXPECT_TRUE(drive().brake_engaged());
}

TEST_F(QuickStopTest, NegativeVoltageRampsUpToZero) {
  quick_stop_from(-4000, QuickStopOption::kQuickStopRamp);
  drive().tick(1040 * kMs);
  EXPECT_NEAR(drive().voltage_v(), -2.0, 1e-12);
}

TEST_F(QuickStopTest, SlowDownRampUsesTheSlowRate) {
  quick_stop_from(5000, QuickStopOption::kSlowDownRamp);
  drive().tick(1100 * kMs);
  EXPECT_NEAR(drive().voltage_v(), 4.0, 1e-12);  // 10 V/s
  drive().tick(1500 * kMs);
  EXPECT_EQ(drive().state(), DriveState::kSwitchOnDisabled);
}

TEST_F(QuickStopTest, StayOptionHoldsQuickStopActiveUntilEnabledAgain) {
  quick_stop_from(1000, QuickStopOption::kQuickStopRampStay);
  drive().tick(1100 * kMs);
  EXPECT_EQ(drive().state(), DriveState::kQuickStopActive);
  EXPECT_EQ(drive().voltage_v(), 0.0);
  EXPECT_TRUE(drive().brake_engaged());  // ramp done: held by the brake
  rpdo(0x000F, 1500, 1200 * kMs);        // transition 16
  EXPECT_EQ(drive().state(), DriveState::kOperationEnabled);
  EXPECT_DOUBLE_EQ(drive().voltage_v(), 1.5);
}

TEST_F(QuickStopTest, DisableDriveOptionCutsTheVoltageAtOnce) {
  quick_stop_from(5000, QuickStopOption::kDisableDrive);
  EXPECT_EQ(drive().state(), DriveState::kSwitchOnDisabled);
  EXPECT_EQ(drive().voltage_v(), 0.0);
  EXPECT_TRUE(drive().brake_engaged());
}

TEST_F(DriveTest, OverCurrentForTheConfiguredTimeFaults) {
  enable(5000);
  for (std::int64_t t = 0; t < 500; t += 10) {
    drive().measure({0, 0.0, 5.0, 2.0}, t * kMs);
  }
  EXPECT_EQ(drive().state(), DriveState::kOperationEnabled);
  EXPECT_TRUE(take().empty());

  drive().measure({0, 0.0, 5.0, -2.0}, 500 * kMs);

  EXPECT_EQ(drive().state(), DriveState::kFaultReactionActive);
  EXPECT_EQ(drive().voltage_v(), 0.0);
  EXPECT_TRUE(drive().brake_engaged());
  const auto frames = take();
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_TRUE(test::same_frame(frames[0], frame(0x082, {0x10, 0x23, 0x03, 0, 0, 0, 0, 0})));
  drive().tick(510 * kMs);
  EXPECT_EQ(drive().state(), DriveState::kFault);
  EXPECT_EQ(drive().statusword() & 0x004F, 0x0008);
}

TEST_F(DriveTest, CurrentBelowTheLimitRestartsTheOverCurrentTimer) {
  enable(5000);
  for (std::int64_t t = 0; t < 2000; t += 10) {
    const double current_a = (t / 10) % 40 == 39 ? 1.0 : 2.0;  // 390 ms at the limit, then not
    drive().measure({0, 0.0, 5.0, current_a}, t * kMs);
  }
  EXPECT_EQ(drive().state(), DriveState::kOperationEnabled);
}

TEST_F(DriveTest, LeavingThePositionLimitsFaultsOnce) {
  enable(1000);
  drive().measure({100000, 0.0, 1.0, 0.1}, 0);
  EXPECT_EQ(drive().state(), DriveState::kOperationEnabled);

  drive().measure({100001, 0.0, 1.0, 0.1}, 10 * kMs);

  EXPECT_EQ(drive().state(), DriveState::kFaultReactionActive);
  EXPECT_EQ(emcy_codes(take()), std::vector<std::uint16_t>{emcy::kPositionLimit});
  EXPECT_EQ(drive().error_register(), error_register::kGeneric | error_register::kDeviceProfile);
  EXPECT_EQ(upload(0x1001).value, error_register::kGeneric | error_register::kDeviceProfile);

  drive().tick(20 * kMs);
  rpdo(0x0000, 0, 30 * kMs);
  rpdo(0x0080, 0, 40 * kMs);  // fault reset
  EXPECT_EQ(drive().state(), DriveState::kSwitchOnDisabled);
  EXPECT_EQ(emcy_codes(take()), std::vector<std::uint16_t>{emcy::kErrorReset});
  EXPECT_EQ(drive().error_register(), 0);
  EXPECT_EQ(upload(0x1001).value, 0u);

  drive().measure({100500, 0.0, 0.0, 0.0}, 50 * kMs);  // still outside: may drive back
  EXPECT_EQ(drive().state(), DriveState::kSwitchOnDisabled);
  drive().measure({0, 0.0, 0.0, 0.0}, 60 * kMs);
  drive().measure({-100001, 0.0, 0.0, 0.0}, 70 * kMs);
  EXPECT_EQ(drive().state(), DriveState::kFaultReactionActive);
}

TEST_F(DriveTest, MalformedRpdoFaultsWithPdoLengthEmcy) {
  enable(1000);
  EXPECT_EQ(send(frame(0x202, {0x0F, 0x00, 0xE8})), RxResult::kWrongDlc);
  EXPECT_EQ(drive().state(), DriveState::kFaultReactionActive);
  EXPECT_EQ(drive().statusword(), 0x021F);
  const auto frames = take();
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_TRUE(test::same_frame(frames[0], frame(0x082, {0x10, 0x82, 0x11, 0, 0, 0, 0, 0})));
  EXPECT_EQ(drive().rx_counters().wrong_dlc, 1u);
}

TEST_F(DriveTest, MalformedRpdoOutsideOperationalIsOnlyCounted) {
  EXPECT_EQ(send(frame(0x202, {0x0F})), RxResult::kWrongDlc);
  EXPECT_EQ(drive().state(), DriveState::kSwitchOnDisabled);
  EXPECT_TRUE(take().empty());
}

TEST_F(DriveTest, FaultResetNeedsARisingEdge) {
  enable(1000);
  send(frame(0x202, {0x8F}));  // malformed: fault
  drive().tick(0);
  ASSERT_EQ(drive().state(), DriveState::kFault);
  rpdo(0x0080, 0);  // the last controlword (0x000F) had bit 7 clear: an edge
  EXPECT_EQ(drive().state(), DriveState::kSwitchOnDisabled);

  send(frame(0x202, {0x8F}));
  drive().tick(0);
  rpdo(0x0080, 0);  // bit 7 was already high: no edge
  EXPECT_EQ(drive().state(), DriveState::kFault);
  rpdo(0x0000, 0);
  rpdo(0x0080, 0);
  EXPECT_EQ(drive().state(), DriveState::kSwitchOnDisabled);
}

TEST_F(DriveTest, BrakeIsEngagedOutsideOperationEnabled) {
  EXPECT_TRUE(drive().brake_engaged());
  enable(500);
  EXPECT_FALSE(drive().brake_engaged());
  rpdo(0x0006, 500);  // shutdown: transition 8
  EXPECT_EQ(drive().state(), DriveState::kReadyToSwitchOn);
  EXPECT_TRUE(drive().brake_engaged());
  EXPECT_EQ(drive().voltage_v(), 0.0);
}

}  // namespace
}  // namespace mrac::drive
