// SimulatedDrive: NMT, heartbeat producer, SDO server and PDOs.
#include "mrac/drive_sim/simulated_drive.hpp"

#include <gtest/gtest.h>

#include <array>

#include "drive_fixture.hpp"
#include "frame_helpers.hpp"

namespace mrac::drive {
namespace {

using test::DriveTest;
using test::frame;
using test::kMs;
using test::same_frame;

TEST(SimulatedDriveCreate, RejectsBadConfiguration) {
  auto config = test::test_drive_config();
  config.node_id = 0;
  EXPECT_FALSE(SimulatedDrive::create(config).has_value());
  config = test::test_drive_config(5, Mapping::kPacked);
  EXPECT_FALSE(SimulatedDrive::create(config).has_value());
  config = test::test_drive_config();
  config.position_min_counts = 10;
  config.position_max_counts = -10;
  EXPECT_FALSE(SimulatedDrive::create(config).has_value());
  config = test::test_drive_config();
  config.current_limit_a = 0.0;
  EXPECT_FALSE(SimulatedDrive::create(config).has_value());
}

TEST(SimulatedDriveBoot, IgnoresFramesUntilBootThenSendsBootUp) {
  auto created = SimulatedDrive::create(test::test_drive_config());
  ASSERT_TRUE(created.has_value());
  SimulatedDrive drive = *created;
  EXPECT_EQ(drive.handle(encode_nmt(NmtCommand::kStart, 0), 0), RxResult::kIgnored);
  EXPECT_EQ(drive.nmt_state(), NmtState::kBootUp);
  EXPECT_EQ(drive.state(), DriveState::kNotReadyToSwitchOn);

  drive.tick(5 * kMs);

  ASSERT_EQ(drive.tx_frames().size(), 1u);
  EXPECT_TRUE(same_frame(drive.tx_frames()[0], frame(0x702, {0x00})));
  EXPECT_EQ(drive.nmt_state(), NmtState::kPreOperational);
  EXPECT_EQ(drive.state(), DriveState::kSwitchOnDisabled);
  EXPECT_TRUE(drive.brake_engaged());
  EXPECT_EQ(drive.voltage_v(), 0.0);
}

TEST_F(DriveTest, HeartbeatProducerFollows0x1017) {
  int heartbeats = 0;
  for (std::int64_t t = 0; t <= 1000 * kMs; t += kMs) {
    drive().tick(t);
    for (const CanFrame& f : take()) {
      ASSERT_TRUE(same_frame(f, frame(0x702, {0x7F})));
      ++heartbeats;
    }
  }
  EXPECT_EQ(heartbeats, 10);  // 100, 200, ..., 1000 ms

  EXPECT_EQ(download(0x1017, 0, 0, 2, 1000 * kMs).type, SdoResponseType::kDownloadAck);
  for (std::int64_t t = 1000 * kMs; t <= 2000 * kMs; t += kMs) {
    drive().tick(t);
  }
  EXPECT_TRUE(take().empty());  // 0 = producer off
}

TEST_F(DriveTest, NmtStartStopAndPreOperationalChangeTheHeartbeatState) {
  send(encode_nmt(NmtCommand::kStart, 0));  // all nodes
  EXPECT_EQ(drive().nmt_state(), NmtState::kOperational);
  send(encode_nmt(NmtCommand::kStop, 3));  // another node
  EXPECT_EQ(drive().nmt_state(), NmtState::kOperational);
  send(encode_nmt(NmtCommand::kStop, 2));
  EXPECT_EQ(drive().nmt_state(), NmtState::kStopped);
  drive().tick(100 * kMs);
  const auto frames = take();
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_TRUE(same_frame(frames[0], frame(0x702, {0x04})));
  send(encode_nmt(NmtCommand::kEnterPreOperational, 2));
  EXPECT_EQ(drive().nmt_state(), NmtState::kPreOperational);
}

TEST_F(DriveTest, StoppedNodeServesNoSdoAndNoPdo) {
  send(encode_nmt(NmtCommand::kStop, 2));
  EXPECT_EQ(
      send(encode_sdo_request(2, {SdoRequestType::kUpload, 0x6041, 0, 0, 0, SdoAbortCode::kNone})),
      RxResult::kIgnored);
  EXPECT_EQ(send(encode_rpdo1(2, {0x0006, 0})), RxResult::kIgnored);
  drive().on_sync({}, 0);
  EXPECT_TRUE(take().empty());
  EXPECT_EQ(drive().state(), DriveState::kSwitchOnDisabled);
}

TEST_F(DriveTest, PdosOnlyInOperational) {
  EXPECT_EQ(send(encode_rpdo1(2, {0x0006, 0})), RxResult::kIgnored);
  EXPECT_EQ(drive().state(), DriveState::kSwitchOnDisabled);
  drive().on_sync({1234, 0.0, 0.0, 0.0}, 0);
  EXPECT_TRUE(take().empty());

  send(encode_nmt(NmtCommand::kStart, 2));
  EXPECT_EQ(send(encode_rpdo1(2, {0x0006, 0})), RxResult::kAccepted);
  EXPECT_EQ(drive().state(), DriveState::kReadyToSwitchOn);
  drive().on_sync({-100000, 300000.4, 1.25, -1.5}, 10 * kMs);

  const auto frames = take();
  ASSERT_EQ(frames.size(), 2u);
  // statusword 0x0231 (ready to switch on, remote), -100000 counts, 1250 mV
  EXPECT_TRUE(
      same_frame(frames[0], frame(0x182, {0x31, 0x02, 0x60, 0x79, 0xFE, 0xFF, 0xE2, 0x04})));
  // 300000 counts/s, -1500 mA
  EXPECT_TRUE(same_frame(frames[1], frame(0x282, {0xE0, 0x93, 0x04, 0x00, 0x24, 0xFA})));
}

TEST_F(DriveTest, ResetNodeRestoresDefaultsAndSendsBootUpAgain) {
  enable(3000);
  EXPECT_EQ(download(0x1017, 0, 250, 2).type, SdoResponseType::kDownloadAck);
  EXPECT_EQ(download(0x6007, 0, 1, 2).type, SdoResponseType::kDownloadAck);

  send(encode_nmt(NmtCommand::kResetNode, 2), 50 * kMs);

  const auto frames = take();
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_TRUE(same_frame(frames[0], frame(0x702, {0x00})));
  EXPECT_EQ(drive().nmt_state(), NmtState::kPreOperational);
  EXPECT_EQ(drive().state(), DriveState::kSwitchOnDisabled);
  EXPECT_EQ(drive().voltage_v(), 0.0);
  EXPECT_EQ(upload(0x1017).value, 100u);
  EXPECT_EQ(upload(0x6007).value, 3u);
}

TEST_F(DriveTest, ResetCommunicationClearsCommunicationObjectsOnly) {
  EXPECT_EQ(download(0x1016, 1, 0x007F0096, 4).type, SdoResponseType::kDownloadAck);
  EXPECT_EQ(download(0x1017, 0, 250, 2).type, SdoResponseType::kDownloadAck);
  EXPECT_EQ(download(0x605A, 0, 6, 2).type, SdoResponseType::kDownloadAck);

  send(encode_nmt(NmtCommand::kResetCommunication, 0));

  const auto frames = take();
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_TRUE(same_frame(frames[0], frame(0x702, {0x00})));
  EXPECT_EQ(upload(0x1016, 1).value, 0u);
  EXPECT_EQ(upload(0x1017).value, 100u);
  EXPECT_EQ(upload(0x605A).value, 6u);  // an application parameter survives
}

TEST_F(DriveTest, SdoUploadsEveryServedObject) {
  drive().measure({-42, 0.0, 0.0, 0.0}, 0);
  const struct {
    std::uint16_t index;
    std::uint8_t sub;
    std::uint32_t value;
    std::uint8_t size;
  } expected[] = {
      {0x1000, 0, 0x00020192, 4}, {0x1001, 0, 0, 1},          {0x1016, 0, 1, 1}, {0x1016, 1, 0, 4},
      {0x1017, 0, 100, 2},        {0x2000, 0, 3500, 4},       {0x6007, 0, 3, 2}, {0x605A, 0, 2, 2},
      {0x6041, 0, 0x0240, 2},     {0x6064, 0, 0xFFFFFFD6, 4},
  };
  for (const auto& e : expected) {
    const SdoResponse r = upload(e.index, e.sub);
    EXPECT_EQ(r.type, SdoResponseType::kUploadData) << std::hex << e.index;
    EXPECT_EQ(r.index, e.index);
    EXPECT_EQ(r.sub_index, e.sub);
    EXPECT_EQ(r.value, e.value) << std::hex << e.index;
    EXPECT_EQ(r.size_bytes, e.size) << std::hex << e.index;
  }
}

TEST_F(DriveTest, SdoDownloadsAreReadBack) {
  EXPECT_EQ(download(0x1016, 1, 0x007F0096, 4).type, SdoResponseType::kDownloadAck);
  EXPECT_EQ(download(0x1017, 0, 20, 2).type, SdoResponseType::kDownloadAck);
  EXPECT_EQ(download(0x6007, 0, 1, 2).type, SdoResponseType::kDownloadAck);
  EXPECT_EQ(download(0x605A, 0, 5, 0).type, SdoResponseType::kDownloadAck);  // size not given
  EXPECT_EQ(upload(0x1016, 1).value, 0x007F0096u);
  EXPECT_EQ(upload(0x1017).value, 20u);
  EXPECT_EQ(upload(0x6007).value, 1u);
  EXPECT_EQ(upload(0x605A).value, 5u);
}

struct AbortCase {
  const char* what;
  SdoRequest request;
  SdoAbortCode code;
};

class SdoAbortTest : public DriveTest, public ::testing::WithParamInterface<AbortCase> {};

TEST_P(SdoAbortTest, AnswersWithTheStandardAbortCode) {
  const AbortCase& c = GetParam();
  const SdoResponse r = sdo(c.request);
  EXPECT_EQ(r.type, SdoResponseType::kAbort);
  EXPECT_EQ(r.index, c.request.index);
  EXPECT_EQ(r.sub_index, c.request.sub_index);
  EXPECT_EQ(r.abort_code, c.code) << std::hex << static_cast<std::uint32_t>(r.abort_code);
}

constexpr auto kUp = SdoRequestType::kUpload;
constexpr auto kDown = SdoRequestType::kDownload;
constexpr auto kNo = SdoAbortCode::kNone;

INSTANTIATE_TEST_SUITE_P(
    EveryAbort, SdoAbortTest,
    ::testing::Values(
        AbortCase{"unknown object", {kUp, 0x1234, 0, 0, 0, kNo}, SdoAbortCode::kNoObject},
        AbortCase{"unknown object write", {kDown, 0x6040, 0, 6, 2, kNo}, SdoAbortCode::kNoObject},
        AbortCase{"sub-index of a VAR", {kUp, 0x1017, 1, 0, 0, kNo}, SdoAbortCode::kNoSubIndex},
        AbortCase{"1016 sub 2", {kUp, 0x1016, 2, 0, 0, kNo}, SdoAbortCode::kNoSubIndex},
        AbortCase{"write statusword", {kDown, 0x6041, 0, 0, 2, kNo}, SdoAbortCode::kReadOnly},
        AbortCase{"write position", {kDown, 0x6064, 0, 0, 4, kNo}, SdoAbortCode::kReadOnly},
        AbortCase{"write resolution", {kDown, 0x2000, 0, 1, 4, kNo}, SdoAbortCode::kReadOnly},
        AbortCase{"write 1016 sub 0", {kDown, 0x1016, 0, 1, 1, kNo}, SdoAbortCode::kReadOnly},
        AbortCase{"write device type", {kDown, 0x1000, 0, 0, 4, kNo}, SdoAbortCode::kReadOnly},
        AbortCase{"write error register", {kDown, 0x1001, 0, 0, 1, kNo}, SdoAbortCode::kReadOnly},
        AbortCase{"1001 sub 1", {kUp, 0x1001, 1, 0, 0, kNo}, SdoAbortCode::kNoSubIndex},
        AbortCase{"4 bytes to a u16", {kDown, 0x1017, 0, 5, 4, kNo}, SdoAbortCode::kLengthMismatch},
        AbortCase{"2 bytes to a u32", {kDown, 0x1016, 1, 5, 2, kNo}, SdoAbortCode::kLengthMismatch},
        AbortCase{"6007 out of range", {kDown, 0x6007, 0, 4, 2, kNo}, SdoAbortCode::kValueRange},
        AbortCase{"605A unsupported", {kDown, 0x605A, 0, 3, 2, kNo}, SdoAbortCode::kValueRange},
        AbortCase{"605A negative", {kDown, 0x605A, 0, 0xFFFF, 2, kNo}, SdoAbortCode::kValueRange},
        AbortCase{"1016 reserved bits",
                  {kDown, 0x1016, 1, 0x017F0096, 4, kNo},
                  SdoAbortCode::kValueRange},
        AbortCase{
            "1016 node 0x80", {kDown, 0x1016, 1, 0x00800096, 4, kNo}, SdoAbortCode::kValueRange}));

TEST_F(DriveTest, InvalidCommandSpecifierIsAborted) {
  for (const std::uint8_t command :
       std::array<std::uint8_t, 6>{0x00, 0x21, 0x60, 0xA0, 0xC0, 0xE0}) {
    send(frame(0x602, {command, 0x17, 0x10, 0x00, 0, 0, 0, 0}));
    const auto frames = take();
    ASSERT_EQ(frames.size(), 1u);
    EXPECT_TRUE(
        same_frame(frames[0], frame(0x582, {0x80, 0x17, 0x10, 0x00, 0x01, 0x00, 0x04, 0x05})));
  }
  EXPECT_EQ(drive().rx_counters().bad_content, 6u);
}

TEST_F(DriveTest, MalformedSdoGetsNoAnswerButIsCounted) {
  EXPECT_EQ(send(frame(0x602, {0x40, 0x17, 0x10, 0x00})), RxResult::kWrongDlc);
  EXPECT_EQ(send(frame(0x603, {0x40, 0x17, 0x10, 0, 0, 0, 0, 0})), RxResult::kIgnored);
  auto rtr = frame(0x602, {});
  rtr.rtr = true;
  EXPECT_EQ(send(rtr), RxResult::kNotClassic);
  EXPECT_EQ(send(frame(0x602, {0x80, 0x17, 0x10, 0, 0, 0, 0, 0})), RxResult::kAccepted);
  EXPECT_TRUE(take().empty());  // an abort from the client needs no answer
  EXPECT_EQ(drive().rx_counters().wrong_dlc, 1u);
  EXPECT_EQ(drive().rx_counters().not_classic, 1u);
}

TEST_F(DriveTest, VoltageIsZeroUnlessOperationEnabled) {
  send(encode_nmt(NmtCommand::kStart, 2));
  rpdo(0x0006, 3000);
  EXPECT_EQ(drive().voltage_v(), 0.0);
  rpdo(0x0007, 3000);
  EXPECT_EQ(drive().voltage_v(), 0.0);
  EXPECT_TRUE(drive().brake_engaged());
  rpdo(0x000F, 3000);
  EXPECT_DOUBLE_EQ(drive().voltage_v(), 3.0);
  EXPECT_FALSE(drive().brake_engaged());
  rpdo(0x000F, -1200);
  EXPECT_DOUBLE_EQ(drive().voltage_v(), -1.2);
  rpdo(0x0007, -1200);  // disable operation
  EXPECT_EQ(drive().state(), DriveState::kSwitchedOn);
  EXPECT_EQ(drive().voltage_v(), 0.0);
  EXPECT_TRUE(drive().brake_engaged());
}

TEST_F(DriveTest, OutOfRangeVoltageIsClampedAndFlagged) {
  enable(0);
  send(frame(0x202, {0x0F, 0x00, 0x70, 0x17}));  // 6000 mV
  EXPECT_DOUBLE_EQ(drive().voltage_v(), 5.0);
  EXPECT_NE(drive().statusword() & statusword::kInternalLimitActive, 0);
  rpdo(0x000F, 4000);
  EXPECT_EQ(drive().statusword() & statusword::kInternalLimitActive, 0);
}

TEST_F(DriveTest, InvalidCommandsAreIgnored) {
  send(encode_nmt(NmtCommand::kStart, 2));
  rpdo(0x000F, 1000);  // enable operation from Switch on disabled
  EXPECT_EQ(drive().state(), DriveState::kSwitchOnDisabled);
  rpdo(0x0080, 0);  // fault reset outside Fault
  EXPECT_EQ(drive().state(), DriveState::kSwitchOnDisabled);
  EXPECT_EQ(drive().voltage_v(), 0.0);
}

TEST(SimulatedDrivePacked, UsesItsSliceAndSendsOneTpdo) {
  auto created = SimulatedDrive::create(test::test_drive_config(3, Mapping::kPacked));
  ASSERT_TRUE(created.has_value());
  SimulatedDrive drive = *created;
  drive.tick(0);
  drive.handle(encode_nmt(NmtCommand::kStart, 0), 0);
  for (const std::uint16_t cw : std::array<std::uint16_t, 3>{0x0006, 0x0007, 0x000F}) {
    EXPECT_EQ(drive.handle(encode_controlword_rpdo(3, cw), 0), RxResult::kAccepted);
  }
  EXPECT_EQ(drive.handle(encode_packed_rpdo({100, 200, -2500, 400}), 0), RxResult::kAccepted);
  EXPECT_EQ(drive.state(), DriveState::kOperationEnabled);
  EXPECT_DOUBLE_EQ(drive.voltage_v(), -2.5);
  EXPECT_EQ(drive.handle(encode_rpdo1(2, {0x0000, 0}), 0), RxResult::kIgnored);
  drive.clear_tx_frames();

  drive.on_sync({777, -80.0, -2.5, 0.3}, 0);

  ASSERT_EQ(drive.tx_frames().size(), 1u);
  // 0x0237, 777 counts = 0x0309, -80 counts/s = -10 LSB = 0xFFF6
  EXPECT_TRUE(same_frame(drive.tx_frames()[0],
                         frame(0x183, {0x37, 0x02, 0x09, 0x03, 0x00, 0x00, 0xF6, 0xFF})));
}

}  // namespace
}  // namespace mrac::drive
