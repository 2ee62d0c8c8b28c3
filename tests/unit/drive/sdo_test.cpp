#include "mrac/drive/sdo.hpp"

#include <gtest/gtest.h>

#include "frame_helpers.hpp"

namespace mrac::drive {
namespace {

using test::frame;
using test::same_frame;

TEST(SdoRequest, UploadIsCcs2WithIndexLittleEndian) {
  const SdoRequest request{SdoRequestType::kUpload, 0x1017, 0x00, 0, 0, SdoAbortCode::kNone};
  EXPECT_TRUE(
      same_frame(encode_sdo_request(3, request), frame(0x603, {0x40, 0x17, 0x10, 0, 0, 0, 0, 0})));
}

TEST(SdoRequest, ExpeditedDownloadSetsNEAndS) {
  // ccs=1 (001), n = 4 - size, e=1, s=1: 4 bytes 0x23, 2 bytes 0x2B, 1 byte 0x2F.
  SdoRequest request{SdoRequestType::kDownload, 0x1016, 0x01, 0x007F0096, 4, SdoAbortCode::kNone};
  EXPECT_TRUE(same_frame(encode_sdo_request(1, request),
                         frame(0x601, {0x23, 0x16, 0x10, 0x01, 0x96, 0x00, 0x7F, 0x00})));
  request = {SdoRequestType::kDownload, 0x1017, 0x00, 0x0064, 2, SdoAbortCode::kNone};
  EXPECT_TRUE(same_frame(encode_sdo_request(2, request),
                         frame(0x602, {0x2B, 0x17, 0x10, 0x00, 0x64, 0x00, 0x00, 0x00})));
  request = {SdoRequestType::kDownload, 0x2001, 0x02, 0xABCD, 1, SdoAbortCode::kNone};
  EXPECT_TRUE(same_frame(encode_sdo_request(2, request),
                         frame(0x602, {0x2F, 0x01, 0x20, 0x02, 0xCD, 0x00, 0x00, 0x00})));
}

TEST(SdoRequest, DecodesEachExpeditedDownloadSize) {
  SdoRequest out;
  ASSERT_EQ(
      decode_sdo_request(frame(0x604, {0x2B, 0x5A, 0x60, 0x00, 0x06, 0x00, 0xEE, 0xEE}), 4, out),
      DecodeStatus::kOk);
  EXPECT_EQ(out.type, SdoRequestType::kDownload);
  EXPECT_EQ(out.index, 0x605A);
  EXPECT_EQ(out.size_bytes, 2);
  EXPECT_EQ(out.value, 6u);  // bytes beyond the size are not data
  ASSERT_EQ(decode_sdo_request(frame(0x604, {0x22, 0x17, 0x10, 0x00, 1, 2, 3, 4}), 4, out),
            DecodeStatus::kOk);
  EXPECT_EQ(out.size_bytes, 0);  // e=1, s=0: size not indicated
  EXPECT_EQ(out.value, 0x04030201u);
}

TEST(SdoRequest, RejectsWhatAnExpeditedServerCannotServe) {
  SdoRequest out;
  const auto with_command = [](std::uint8_t command) {
    return frame(0x601, {command, 0x17, 0x10, 0x00, 0, 0, 0, 0});
  };
  EXPECT_EQ(decode_sdo_request(with_command(0x21), 1, out), DecodeStatus::kBadContent);  // e=0
  EXPECT_EQ(decode_sdo_request(with_command(0x26), 1, out), DecodeStatus::kBadContent);  // s=0,n
  EXPECT_EQ(decode_sdo_request(with_command(0x33), 1, out), DecodeStatus::kBadContent);  // bit 4
  EXPECT_EQ(decode_sdo_request(with_command(0x00), 1, out), DecodeStatus::kBadContent);  // segment
  EXPECT_EQ(decode_sdo_request(with_command(0x60), 1, out), DecodeStatus::kBadContent);  // ccs 3
  EXPECT_EQ(decode_sdo_request(with_command(0xC0), 1, out), DecodeStatus::kBadContent);  // block
  EXPECT_EQ(decode_sdo_request(with_command(0xE0), 1, out), DecodeStatus::kBadContent);  // ccs 7
  EXPECT_EQ(decode_sdo_request(with_command(0x41), 1, out), DecodeStatus::kBadContent);
  EXPECT_EQ(out.index, 0x1017);  // still filled, for the abort response
  EXPECT_EQ(decode_sdo_request(frame(0x601, {0x40, 0x17, 0x10, 0x00}), 1, out),
            DecodeStatus::kWrongDlc);
  EXPECT_EQ(decode_sdo_request(with_command(0x40), 2, out), DecodeStatus::kWrongId);
}

TEST(SdoResponse, UploadResponseSizes) {
  SdoResponse response{SdoResponseType::kUploadData, 0x6064, 0, 0xFFFFFF9C, 4, SdoAbortCode::kNone};
  EXPECT_TRUE(same_frame(encode_sdo_response(1, response),
                         frame(0x581, {0x43, 0x64, 0x60, 0x00, 0x9C, 0xFF, 0xFF, 0xFF})));
  response = {SdoResponseType::kUploadData, 0x6041, 0, 0x0237, 2, SdoAbortCode::kNone};
  EXPECT_TRUE(same_frame(encode_sdo_response(1, response),
                         frame(0x581, {0x4B, 0x41, 0x60, 0x00, 0x37, 0x02, 0x00, 0x00})));
  response = {SdoResponseType::kUploadData, 0x1016, 0, 1, 1, SdoAbortCode::kNone};
  EXPECT_TRUE(same_frame(encode_sdo_response(1, response),
                         frame(0x581, {0x4F, 0x16, 0x10, 0x00, 0x01, 0x00, 0x00, 0x00})));
}

TEST(SdoResponse, DownloadAckAndAbort) {
  SdoResponse response{SdoResponseType::kDownloadAck, 0x1017, 0, 0, 0, SdoAbortCode::kNone};
  EXPECT_TRUE(same_frame(encode_sdo_response(2, response),
                         frame(0x582, {0x60, 0x17, 0x10, 0x00, 0, 0, 0, 0})));
  EXPECT_TRUE(same_frame(encode_sdo_abort(2, 0x1234, 0x05, SdoAbortCode::kNoObject),
                         frame(0x582, {0x80, 0x34, 0x12, 0x05, 0x00, 0x00, 0x02, 0x06})));
  EXPECT_TRUE(same_frame(encode_sdo_abort(2, 0x1017, 0x00, SdoAbortCode::kTimeout, true),
                         frame(0x602, {0x80, 0x17, 0x10, 0x00, 0x00, 0x00, 0x04, 0x05})));
}

TEST(SdoResponse, RoundTripsEveryType) {
  const SdoResponse sent[] = {
      {SdoResponseType::kUploadData, 0x2000, 0, 3500, 4, SdoAbortCode::kNone},
      {SdoResponseType::kUploadData, 0x6007, 0, 3, 2, SdoAbortCode::kNone},
      {SdoResponseType::kDownloadAck, 0x605A, 0, 0, 0, SdoAbortCode::kNone},
      {SdoResponseType::kAbort, 0x6041, 0, 0, 0, SdoAbortCode::kReadOnly},
  };
  for (const SdoResponse& s : sent) {
    SdoResponse got;
    ASSERT_EQ(decode_sdo_response(encode_sdo_response(4, s), 4, got), DecodeStatus::kOk);
    EXPECT_EQ(got.type, s.type);
    EXPECT_EQ(got.index, s.index);
    EXPECT_EQ(got.value, s.value);
    EXPECT_EQ(got.size_bytes, s.size_bytes);
    EXPECT_EQ(got.abort_code, s.abort_code);
  }
}

TEST(SdoResponse, RejectsSegmentedUploadAndReservedBits) {
  SdoResponse got;
  EXPECT_EQ(decode_sdo_response(frame(0x581, {0x41, 0x00, 0x20, 0, 8, 0, 0, 0}), 1, got),
            DecodeStatus::kBadContent);
  EXPECT_EQ(decode_sdo_response(frame(0x581, {0x61, 0x00, 0x20, 0, 0, 0, 0, 0}), 1, got),
            DecodeStatus::kBadContent);
  EXPECT_EQ(decode_sdo_response(frame(0x581, {0x20, 0x00, 0x20, 0, 0, 0, 0, 0}), 1, got),
            DecodeStatus::kBadContent);
}

TEST(SdoAbortCode, MatchesCia301Table) {
  EXPECT_EQ(static_cast<std::uint32_t>(SdoAbortCode::kNoObject), 0x06020000u);
  EXPECT_EQ(static_cast<std::uint32_t>(SdoAbortCode::kNoSubIndex), 0x06090011u);
  EXPECT_EQ(static_cast<std::uint32_t>(SdoAbortCode::kReadOnly), 0x06010002u);
  EXPECT_EQ(static_cast<std::uint32_t>(SdoAbortCode::kWriteOnly), 0x06010001u);
  EXPECT_EQ(static_cast<std::uint32_t>(SdoAbortCode::kLengthMismatch), 0x06070010u);
  EXPECT_EQ(static_cast<std::uint32_t>(SdoAbortCode::kValueRange), 0x06090030u);
  EXPECT_EQ(static_cast<std::uint32_t>(SdoAbortCode::kCommandSpecifier), 0x05040001u);
  EXPECT_EQ(static_cast<std::uint32_t>(SdoAbortCode::kGeneral), 0x08000000u);
  EXPECT_EQ(static_cast<std::uint32_t>(SdoAbortCode::kTimeout), 0x05040000u);
}

}  // namespace
}  // namespace mrac::drive
