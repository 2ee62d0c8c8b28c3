#include "mrac/drive/cia301.hpp"

#include <gtest/gtest.h>

#include "frame_helpers.hpp"

namespace mrac::drive {
namespace {

using test::frame;
using test::same_frame;

TEST(Nmt, EncodesCommandThenNode) {
  EXPECT_TRUE(same_frame(encode_nmt(NmtCommand::kStart, 0), frame(0x000, {0x01, 0x00})));
  EXPECT_TRUE(same_frame(encode_nmt(NmtCommand::kStop, 3), frame(0x000, {0x02, 0x03})));
  EXPECT_TRUE(
      same_frame(encode_nmt(NmtCommand::kEnterPreOperational, 4), frame(0x000, {0x80, 0x04})));
  EXPECT_TRUE(same_frame(encode_nmt(NmtCommand::kResetNode, 1), frame(0x000, {0x81, 0x01})));
  EXPECT_TRUE(
      same_frame(encode_nmt(NmtCommand::kResetCommunication, 2), frame(0x000, {0x82, 0x02})));
}

TEST(Nmt, DecodesHandWrittenFrame) {
  NmtMessage message;
  ASSERT_EQ(decode_nmt(frame(0x000, {0x81, 0x7F}), message), DecodeStatus::kOk);
  EXPECT_EQ(message.command, NmtCommand::kResetNode);
  EXPECT_EQ(message.node_id, 0x7F);
}

TEST(Nmt, RejectsMalformedFrames) {
  NmtMessage message;
  EXPECT_EQ(decode_nmt(frame(0x001, {0x01, 0x00}), message), DecodeStatus::kWrongId);
  EXPECT_EQ(decode_nmt(frame(0x000, {0x01}), message), DecodeStatus::kWrongDlc);
  EXPECT_EQ(decode_nmt(frame(0x000, {0x01, 0x00, 0x00}), message), DecodeStatus::kWrongDlc);
  EXPECT_EQ(decode_nmt(frame(0x000, {0x03, 0x00}), message), DecodeStatus::kBadContent);
  EXPECT_EQ(decode_nmt(frame(0x000, {0x01, 0x80}), message), DecodeStatus::kBadContent);
  auto rtr = frame(0x000, {0x01, 0x00});
  rtr.rtr = true;
  EXPECT_EQ(decode_nmt(rtr, message), DecodeStatus::kNotClassic);
  auto extended = frame(0x000, {0x01, 0x00});
  extended.extended = true;
  EXPECT_EQ(decode_nmt(extended, message), DecodeStatus::kNotClassic);
}

TEST(Sync, IsId0x080WithNoData) {
  EXPECT_TRUE(same_frame(encode_sync(), frame(0x080, {})));
  EXPECT_EQ(decode_sync(frame(0x080, {})), DecodeStatus::kOk);
  EXPECT_EQ(decode_sync(frame(0x080, {0x01})), DecodeStatus::kWrongDlc);
  EXPECT_EQ(decode_sync(frame(0x081, {})), DecodeStatus::kWrongId);
}

TEST(Heartbeat, EncodesEachState) {
  EXPECT_TRUE(same_frame(encode_heartbeat(1, NmtState::kBootUp), frame(0x701, {0x00})));
  EXPECT_TRUE(same_frame(encode_heartbeat(2, NmtState::kStopped), frame(0x702, {0x04})));
  EXPECT_TRUE(same_frame(encode_heartbeat(3, NmtState::kOperational), frame(0x703, {0x05})));
  EXPECT_TRUE(same_frame(encode_heartbeat(0x7F, NmtState::kPreOperational), frame(0x77F, {0x7F})));
}

TEST(Heartbeat, RoundTripsAndRejectsBadFrames) {
  Heartbeat heartbeat;
  ASSERT_EQ(decode_heartbeat(encode_heartbeat(4, NmtState::kOperational), heartbeat),
            DecodeStatus::kOk);
  EXPECT_EQ(heartbeat.node_id, 4);
  EXPECT_EQ(heartbeat.state, NmtState::kOperational);
  EXPECT_EQ(decode_heartbeat(frame(0x700, {0x05}), heartbeat), DecodeStatus::kWrongId);
  EXPECT_EQ(decode_heartbeat(frame(0x780, {0x05}), heartbeat), DecodeStatus::kWrongId);
  EXPECT_EQ(decode_heartbeat(frame(0x701, {}), heartbeat), DecodeStatus::kWrongDlc);
  EXPECT_EQ(decode_heartbeat(frame(0x701, {0x85}), heartbeat), DecodeStatus::kBadContent);
  EXPECT_EQ(decode_heartbeat(frame(0x701, {0x01}), heartbeat), DecodeStatus::kBadContent);
}

TEST(Emcy, IsCodeLittleEndianRegisterThenVendorBytes) {
  const Emcy emcy{2, 0x2310, 0x03, {0xA1, 0xA2, 0xA3, 0xA4, 0xA5}};
  EXPECT_TRUE(same_frame(encode_emcy(emcy),
                         frame(0x082, {0x10, 0x23, 0x03, 0xA1, 0xA2, 0xA3, 0xA4, 0xA5})));
  Emcy decoded;
  ASSERT_EQ(decode_emcy(frame(0x084, {0x30, 0x81, 0x11, 0, 0, 0, 0, 9}), decoded),
            DecodeStatus::kOk);
  EXPECT_EQ(decoded.node_id, 4);
  EXPECT_EQ(decoded.error_code, 0x8130);
  EXPECT_EQ(decoded.error_register, 0x11);
  EXPECT_EQ(decoded.vendor[4], 9);
}

TEST(Emcy, RejectsSyncIdAndShortFrames) {
  Emcy decoded;
  EXPECT_EQ(decode_emcy(frame(0x080, {0, 0, 0, 0, 0, 0, 0, 0}), decoded), DecodeStatus::kWrongId);
  EXPECT_EQ(decode_emcy(frame(0x081, {0x10, 0x23, 0x03}), decoded), DecodeStatus::kWrongDlc);
}

TEST(Classify, NamesThePredefinedConnectionSet) {
  EXPECT_EQ(classify(0x000).type, CobType::kNmt);
  EXPECT_EQ(classify(0x080).type, CobType::kSync);
  EXPECT_EQ(classify(0x083).type, CobType::kEmcy);
  EXPECT_EQ(classify(0x083).node_id, 3);
  EXPECT_EQ(classify(0x100).type, CobType::kTime);
  EXPECT_EQ(classify(0x184).type, CobType::kTpdo1);
  EXPECT_EQ(classify(0x200).type, CobType::kRpdo1);
  EXPECT_EQ(classify(0x200).node_id, 0);
  EXPECT_EQ(classify(0x282).type, CobType::kTpdo2);
  EXPECT_EQ(classify(0x581).type, CobType::kSdoResponse);
  EXPECT_EQ(classify(0x601).type, CobType::kSdoRequest);
  EXPECT_EQ(classify(0x77F).type, CobType::kHeartbeat);
  EXPECT_EQ(classify(0x77F).node_id, 0x7F);
  EXPECT_EQ(classify(0x001).type, CobType::kUnknown);
  EXPECT_EQ(classify(0x600).type, CobType::kUnknown);
  EXPECT_EQ(classify(0x7E5).type, CobType::kUnknown);  // LSS
  EXPECT_EQ(classify(0x800).type, CobType::kUnknown);
}

}  // namespace
}  // namespace mrac::drive
