// DriveProxy and SdoClient against SimulatedDrive in a pure loop: no sockets, simulated time.
#include "mrac/drive/drive_proxy.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "drive_fixture.hpp"
#include "frame_helpers.hpp"
#include "mrac/drive/sdo_client.hpp"
#include "mrac/drive_sim/simulated_drive.hpp"

namespace mrac::drive {
namespace {

using test::frame;
using test::kMs;

// One drive and the master's view of it, wired back to back.
class MasterLoop {
 public:
  explicit MasterLoop(Mapping mapping = Mapping::kDefault)
      : drive_(*SimulatedDrive::create(test::test_drive_config(2, mapping))),
        proxy_(2, mapping),
        sdo_(2, 100 * kMs) {}

  // The drive's frames go to the proxy and the SDO client; returns them too.
  std::vector<CanFrame> deliver() {
    std::vector<CanFrame> frames(drive_.tx_frames().begin(), drive_.tx_frames().end());
    drive_.clear_tx_frames();
    for (const CanFrame& f : frames) {
      proxy_.handle(f, now_ns_);
      sdo_.handle(f);
    }
    return frames;
  }

  // One control cycle: SYNC -> TPDOs, then the controlword for `request` in an RPDO.
  std::uint16_t cycle(DriveRequest request, std::int16_t voltage_mv = 0) {
    now_ns_ += 10 * kMs;
    drive_.tick(now_ns_);
    drive_.on_sync(MotorSample{}, now_ns_);
    deliver();
    proxy_.close_cycle();
    const std::uint16_t cw = proxy_.next_controlword(request);
    drive_.handle(encode_rpdo1(2, Rpdo1{cw, voltage_mv}), now_ns_);
    deliver();
    return cw;
  }

  SimulatedDrive drive_;
  DriveProxy proxy_;
  SdoClient sdo_;
  std::int64_t now_ns_ = 0;
};

TEST(DriveProxy, LearnsBootUpAndNmtStateFromHeartbeats) {
  MasterLoop loop;
  EXPECT_FALSE(loop.proxy_.nmt_state().has_value());
  EXPECT_FALSE(loop.proxy_.heartbeat_age_ns(0).has_value());

  loop.drive_.tick(0);
  loop.deliver();

  EXPECT_EQ(loop.proxy_.nmt_state(), NmtState::kBootUp);
  EXPECT_EQ(loop.proxy_.boot_count(), 1u);
  EXPECT_EQ(loop.proxy_.heartbeat_age_ns(30 * kMs), 30 * kMs);
  loop.drive_.tick(100 * kMs);
  loop.now_ns_ = 100 * kMs;
  loop.deliver();
  EXPECT_EQ(loop.proxy_.nmt_state(), NmtState::kPreOperational);
  EXPECT_EQ(loop.proxy_.heartbeat_age_ns(100 * kMs), 0);
}

TEST(DriveProxy, EnableSequenceStepsThroughCia402States) {
  MasterLoop loop;
  loop.drive_.tick(0);
  loop.drive_.handle(encode_nmt(NmtCommand::kStart, 0), 0);

  std::vector<std::uint16_t> words;
  std::vector<DriveState> states;
  for (int i = 0; i < 6 && !loop.proxy_.reached(DriveRequest::kEnableOperation); ++i) {
    words.push_back(loop.cycle(DriveRequest::kEnableOperation, 1500));
    states.push_back(loop.drive_.state());
  }

  EXPECT_EQ(words, (std::vector<std::uint16_t>{0x0006, 0x0007, 0x000F, 0x000F}));
  EXPECT_EQ(states, (std::vector<DriveState>{DriveState::kReadyToSwitchOn, DriveState::kSwitchedOn,
                                             DriveState::kOperationEnabled,
                                             DriveState::kOperationEnabled}));
  EXPECT_DOUBLE_EQ(loop.drive_.voltage_v(), 1.5);
  EXPECT_EQ(loop.proxy_.feedback().statusword, 0x0237);
  EXPECT_EQ(loop.proxy_.gap_cycles(), 0u);
}

TEST(DriveProxy, QuickStopThenFaultResetThenEnableAgain) {
  MasterLoop loop;
  loop.drive_.tick(0);
  loop.drive_.handle(encode_nmt(NmtCommand::kStart, 0), 0);
  for (int i = 0; i < 4; ++i) {
    loop.cycle(DriveRequest::kEnableOperation, 2000);
  }
  ASSERT_EQ(loop.drive_.state(), DriveState::kOperationEnabled);

  EXPECT_EQ(loop.cycle(DriveRequest::kQuickStop), 0x0002);
  EXPECT_EQ(loop.drive_.state(), DriveState::kQuickStopActive);
  for (int i = 0; i < 6; ++i) {
    loop.cycle(DriveRequest::kQuickStop);  // 2 V at 50 V/s: 40 ms
  }
  EXPECT_TRUE(loop.proxy_.reached(DriveRequest::kQuickStop));
  EXPECT_EQ(loop.drive_.state(), DriveState::kSwitchOnDisabled);

  loop.drive_.handle(frame(0x202, {0x00}), loop.now_ns_);  // malformed RPDO: Fault
  loop.deliver();
  EXPECT_EQ(loop.proxy_.last_emcy_code(), emcy::kPdoLength);
  loop.cycle(DriveRequest::kFaultReset);
  ASSERT_EQ(loop.proxy_.state(), DriveState::kFault);
  for (int i = 0; i < 4 && !loop.proxy_.reached(DriveRequest::kFaultReset); ++i) {
    loop.cycle(DriveRequest::kFaultReset);
  }
  EXPECT_EQ(loop.drive_.state(), DriveState::kSwitchOnDisabled);
  EXPECT_EQ(loop.proxy_.last_emcy_code(), emcy::kErrorReset);

  for (int i = 0; i < 4; ++i) {
    loop.cycle(DriveRequest::kEnableOperation, 500);
  }
  EXPECT_EQ(loop.drive_.state(), DriveState::kOperationEnabled);
}

TEST(DriveProxy, FaultIsNotResetWithoutAnExplicitRequest) {
  MasterLoop loop;
  loop.drive_.tick(0);
  loop.drive_.handle(encode_nmt(NmtCommand::kStart, 0), 0);
  loop.drive_.handle(frame(0x202, {0x00}), 0);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(loop.cycle(DriveRequest::kEnableOperation), 0x0000);
  }
  EXPECT_EQ(loop.drive_.state(), DriveState::kFault);
}

TEST(DriveProxy, CountsTpdoGapsAndDuplicates) {
  DriveProxy proxy(1, Mapping::kDefault);
  const CanFrame tpdo1 = encode_tpdo1(1, Tpdo1{0x0237, 10, 0});
  const CanFrame tpdo2 = encode_tpdo2(1, Tpdo2{5, 0});
  proxy.handle(tpdo1, 0);
  proxy.handle(tpdo2, 0);
  proxy.close_cycle();
  EXPECT_EQ(proxy.gap_cycles(), 0u);
  proxy.handle(tpdo1, 0);
  proxy.close_cycle();  // TPDO2 missing
  proxy.close_cycle();  // both missing
  EXPECT_EQ(proxy.tpdo1_gap().consecutive, 1u);
  EXPECT_EQ(proxy.tpdo2_gap().consecutive, 2u);
  EXPECT_EQ(proxy.gap_cycles(), 2u);
  proxy.handle(tpdo1, 0);
  proxy.handle(tpdo1, 0);
  proxy.handle(tpdo2, 0);
  proxy.close_cycle();
  EXPECT_EQ(proxy.gap_cycles(), 0u);
  EXPECT_EQ(proxy.tpdo1_gap().missed, 1u);
  EXPECT_EQ(proxy.tpdo2_gap().missed, 2u);
  EXPECT_EQ(proxy.tpdo1_gap().duplicates, 1u);
}

TEST(DriveProxy, RejectsImpossibleStatuswordAndForeignFrames) {
  DriveProxy proxy(1, Mapping::kDefault);
  EXPECT_EQ(proxy.handle(encode_tpdo1(1, Tpdo1{0x0001, 10, 0}), 0), RxResult::kBadContent);
  EXPECT_FALSE(proxy.state().has_value());
  EXPECT_EQ(proxy.handle(encode_tpdo1(2, Tpdo1{0x0237, 10, 0}), 0), RxResult::kIgnored);
  EXPECT_EQ(proxy.handle(frame(0x181, {0x37, 0x02}), 0), RxResult::kWrongDlc);
  EXPECT_EQ(proxy.handle(frame(0x081, {0x10, 0x23}), 0), RxResult::kWrongDlc);
  EXPECT_EQ(proxy.rx_counters().bad(), 3u);
}

TEST(DriveProxy, PackedMappingReadsOneTpdoAndFlagsControlwordChanges) {
  MasterLoop loop(Mapping::kPacked);
  loop.drive_.tick(0);
  loop.drive_.handle(encode_nmt(NmtCommand::kStart, 0), 0);
  loop.drive_.on_sync({5, 800.0, 0.0, 0.0}, 0);
  loop.deliver();
  loop.proxy_.close_cycle();
  EXPECT_EQ(loop.proxy_.state(), DriveState::kSwitchOnDisabled);
  EXPECT_EQ(loop.proxy_.feedback().velocity_counts_s, 800);
  EXPECT_EQ(loop.proxy_.gap_cycles(), 0u);
  EXPECT_EQ(loop.proxy_.next_controlword(DriveRequest::kShutdown), 0x0006);
  EXPECT_TRUE(loop.proxy_.controlword_changed());
  EXPECT_EQ(loop.proxy_.next_controlword(DriveRequest::kShutdown), 0x0006);
  EXPECT_FALSE(loop.proxy_.controlword_changed());
}

TEST(SdoClient, ReadsAndWritesThroughTheDrive) {
  MasterLoop loop;
  loop.drive_.tick(0);
  loop.deliver();

  auto request = loop.sdo_.read(0x2000, 0, 0);
  ASSERT_TRUE(request.has_value());
  EXPECT_FALSE(loop.sdo_.read(0x1017, 0, 0).has_value());  // one transfer at a time
  loop.drive_.handle(*request, 0);
  loop.deliver();
  EXPECT_EQ(loop.sdo_.status(), SdoClientStatus::kDone);
  EXPECT_EQ(loop.sdo_.value(), 3500u);
  EXPECT_EQ(loop.sdo_.size_bytes(), 4);

  request = loop.sdo_.write(0x1016, 1, (0x7FU << 16U) | 150U, 4, 0);
  ASSERT_TRUE(request.has_value());
  loop.drive_.handle(*request, 0);
  loop.deliver();
  EXPECT_EQ(loop.sdo_.status(), SdoClientStatus::kDone);

  request = loop.sdo_.write(0x6041, 0, 0, 2, 0);
  loop.drive_.handle(*request, 0);
  loop.deliver();
  EXPECT_EQ(loop.sdo_.status(), SdoClientStatus::kAborted);
  EXPECT_EQ(loop.sdo_.abort_code(), SdoAbortCode::kReadOnly);
}

TEST(SdoClient, TimesOutAndSendsAnAbort) {
  SdoClient client(3, 100 * kMs);
  ASSERT_TRUE(client.read(0x6064, 0, 0).has_value());
  EXPECT_FALSE(client.tick(99 * kMs).has_value());
  const auto abort = client.tick(100 * kMs);
  ASSERT_TRUE(abort.has_value());
  EXPECT_TRUE(
      test::same_frame(*abort, frame(0x603, {0x80, 0x64, 0x60, 0x00, 0x00, 0x00, 0x04, 0x05})));
  EXPECT_EQ(client.status(), SdoClientStatus::kTimedOut);
  // a late answer is ignored, not taken as the result
  SdoResponse late{SdoResponseType::kUploadData, 0x6064, 0, 7, 4, SdoAbortCode::kNone};
  EXPECT_EQ(client.handle(encode_sdo_response(3, late)), RxResult::kIgnored);
  EXPECT_EQ(client.status(), SdoClientStatus::kTimedOut);
}

TEST(SdoClient, RejectsAResponseForAnotherObject) {
  SdoClient client(3, 100 * kMs);
  ASSERT_TRUE(client.read(0x6064, 0, 0).has_value());
  SdoResponse other{SdoResponseType::kUploadData, 0x6041, 0, 7, 2, SdoAbortCode::kNone};
  EXPECT_EQ(client.handle(encode_sdo_response(3, other)), RxResult::kBadContent);
  EXPECT_TRUE(client.busy());
  SdoResponse ack{SdoResponseType::kDownloadAck, 0x6064, 0, 0, 0, SdoAbortCode::kNone};
  EXPECT_EQ(client.handle(encode_sdo_response(3, ack)), RxResult::kBadContent);
  EXPECT_TRUE(client.busy());
}

}  // namespace
}  // namespace mrac::drive
