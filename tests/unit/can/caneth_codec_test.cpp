#include "mrac/can/caneth_codec.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "caneth_fuzz_harness.hpp"
#include "scripted_bus.hpp"

namespace mrac::can {
namespace {

using testing::same_frame;
using Bytes = std::vector<std::uint8_t>;

// The 10-byte header, written out from the protocol: "ISO11898", version 1, frame count.
Bytes header(std::uint8_t count) {
  return {0x49, 0x53, 0x4F, 0x31, 0x31, 0x38, 0x39, 0x38, 0x01, count};
}

Bytes without_last(Bytes bytes) {
  bytes.pop_back();
  return bytes;
}

Bytes concat(Bytes a, const Bytes& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

Bytes encode(std::span<const CanFrame> frames) {
  std::array<std::uint8_t, kCanEthMaxDatagramBytes> out{};
  const std::size_t size = encode_datagram(frames, out);
  return Bytes(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(size));
}

// Frame i of the 16-frame datagram: standard id 0x181 + i for even i, extended 0x18FF0000 + i
// for odd i; DLC i % 9; data bytes 0x10 * i + k; frame 12 is an RTR frame with DLC 3.
CanFrame sixteen_frame(std::uint32_t i) {
  CanFrame frame;
  frame.extended = i % 2 == 1;
  frame.id = frame.extended ? 0x18FF0000 + i : 0x181 + i;
  frame.dlc = static_cast<std::uint8_t>(i % 9);
  frame.rtr = i == 12;
  for (std::uint32_t k = 0; k < frame.dlc && !frame.rtr; ++k) {
    frame.data[k] = static_cast<std::uint8_t>(0x10 * i + k);
  }
  return frame;
}

// clang-format off
const Bytes kSixteenFrames = {
    // id (LE)              dlc   data (8 bytes, zero padded)                     ext   rtr
    0x81, 0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
    0x01, 0x00, 0xFF, 0x18, 0x01, 0x10, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x01, 0x00,
    0x83, 0x01, 0x00, 0x00, 0x02, 0x20, 0x21, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
    0x03, 0x00, 0xFF, 0x18, 0x03, 0x30, 0x31, 0x32, 0x00, 0x00, 0x00, 0x00, 0x00, 0x01, 0x00,
    0x85, 0x01, 0x00, 0x00, 0x04, 0x40, 0x41, 0x42, 0x43, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
    0x05, 0x00, 0xFF, 0x18, 0x05, 0x50, 0x51, 0x52, 0x53, 0x54, 0x00, 0x00, 0x00, 0x01, 0x00,
    0x87, 0x01, 0x00, 0x00, 0x06, 0x60, 0x61, 0x62, 0x63, 0x64, 0x65, 0x00, 0x00, 0x00, 0x00,
    0x07, 0x00, 0xFF, 0x18, 0x07, 0x70, 0x71, 0x72, 0x73, 0x74, 0x75, 0x76, 0x00, 0x01, 0x00,
    0x89, 0x01, 0x00, 0x00, 0x08, 0x80, 0x81, 0x82, 0x83, 0x84, 0x85, 0x86, 0x87, 0x00, 0x00,
    0x09, 0x00, 0xFF, 0x18, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x01, 0x00,
    0x8B, 0x01, 0x00, 0x00, 0x01, 0xA0, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
    0x0B, 0x00, 0xFF, 0x18, 0x02, 0xB0, 0xB1, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x01, 0x00,
    0x8D, 0x01, 0x00, 0x00, 0x03, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x01,
    0x0D, 0x00, 0xFF, 0x18, 0x04, 0xD0, 0xD1, 0xD2, 0xD3, 0x00, 0x00, 0x00, 0x00, 0x01, 0x00,
    0x8F, 0x01, 0x00, 0x00, 0x05, 0xE0, 0xE1, 0xE2, 0xE3, 0xE4, 0x00, 0x00, 0x00, 0x00, 0x00,
    0x0F, 0x00, 0xFF, 0x18, 0x06, 0xF0, 0xF1, 0xF2, 0xF3, 0xF4, 0xF5, 0x00, 0x00, 0x01, 0x00,
};
// clang-format on

TEST(CanEthCodec, EncodesOneStandardFrameAsTheSpecSays) {
  CanFrame frame;
  frame.id = 0x123;
  frame.dlc = 2;
  frame.data = {0xDE, 0xAD, 0x55};  // the third byte is beyond the DLC: padding must be zero

  const Bytes bytes = encode(std::span<const CanFrame>(&frame, 1));

  const Bytes expected = concat(header(1), {0x23, 0x01, 0x00, 0x00, 0x02, 0xDE, 0xAD, 0x00, 0x00,
                                            0x00, 0x00, 0x00, 0x00, 0x00, 0x00});
  EXPECT_EQ(bytes, expected);
}

TEST(CanEthCodec, EncodesExtendedAndRtrFrames) {
  CanFrame extended;
  extended.id = 0x18FF50E5;
  extended.extended = true;
  extended.dlc = 8;
  extended.data = {1, 2, 3, 4, 5, 6, 7, 8};
  CanFrame rtr;
  rtr.id = 0x701;
  rtr.rtr = true;
  rtr.dlc = 1;
  rtr.data = {0xFF};  // an RTR frame carries no data
  const std::array frames = {extended, rtr};

  const Bytes bytes = encode(frames);

  const Bytes expected =
      concat(concat(header(2), {0xE5, 0x50, 0xFF, 0x18, 0x08, 1, 2, 3, 4, 5, 6, 7, 8, 0x01, 0x00}),
             {0x01, 0x07, 0x00, 0x00, 0x01, 0, 0, 0, 0, 0, 0, 0, 0, 0x00, 0x01});
  EXPECT_EQ(bytes, expected);
}

TEST(CanEthCodec, EncodesAndDecodesEveryCountFrom1To16) {
  const Bytes full = concat(header(16), kSixteenFrames);
  std::vector<CanFrame> frames;
  for (std::uint32_t n = 1; n <= 16; ++n) {
    frames.push_back(sixteen_frame(n - 1));
    Bytes expected = header(static_cast<std::uint8_t>(n));
    expected.insert(expected.end(), kSixteenFrames.begin(),
                    kSixteenFrames.begin() + static_cast<std::ptrdiff_t>(15 * n));

    const Bytes bytes = encode(frames);
    std::array<CanFrame, kCanEthMaxFrames> decoded{};
    const DecodeResult result = decode_datagram(expected, decoded);

    EXPECT_EQ(bytes, expected) << n << " frames";
    ASSERT_EQ(result.status, DatagramStatus::kOk) << n << " frames";
    ASSERT_EQ(result.count, n);
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_TRUE(same_frame(decoded[i], frames[i])) << "frame " << i << " of " << n;
    }
  }
  EXPECT_EQ(full.size(), kCanEthMaxDatagramBytes);
}

TEST(CanEthCodec, RefusesToEncodeWhatCanEthCannotCarry) {
  std::array<std::uint8_t, kCanEthMaxDatagramBytes> out{};
  std::array<CanFrame, 17> seventeen{};
  CanFrame bad_id;
  bad_id.id = 0x800;
  CanFrame bad_dlc;
  bad_dlc.dlc = 9;
  CanFrame error_frame;
  error_frame.error = true;
  std::array<std::uint8_t, 24> short_out{};

  EXPECT_EQ(encode_datagram({}, out), 0U);
  EXPECT_EQ(encode_datagram(seventeen, out), 0U);
  EXPECT_EQ(encode_datagram(std::span<const CanFrame>(&bad_id, 1), out), 0U);
  EXPECT_EQ(encode_datagram(std::span<const CanFrame>(&bad_dlc, 1), out), 0U);
  EXPECT_EQ(encode_datagram(std::span<const CanFrame>(&error_frame, 1), out), 0U);
  EXPECT_EQ(encode_datagram(std::span<const CanFrame>(seventeen.data(), 1), short_out), 0U);
}

TEST(CanEthCodec, DecodeZeroesPaddingAndRtrData) {
  Bytes bytes = concat(header(2),
                       {0x10, 0x00, 0x00, 0x00, 0x01, 0xAA, 0xBB, 0xCC, 0, 0, 0, 0, 0, 0x00, 0x00});
  bytes = concat(bytes, {0x11, 0x00, 0x00, 0x00, 0x02, 0xAA, 0xBB, 0, 0, 0, 0, 0, 0, 0x00, 0x01});
  std::array<CanFrame, 2> frames{};

  const DecodeResult result = decode_datagram(bytes, frames);

  ASSERT_EQ(result.status, DatagramStatus::kOk);
  EXPECT_EQ(frames[0].data, (std::array<std::uint8_t, 8>{0xAA}));
  EXPECT_TRUE(frames[1].rtr);
  EXPECT_EQ(frames[1].dlc, 2);
  EXPECT_EQ(frames[1].data, (std::array<std::uint8_t, 8>{}));
}

struct MalformedCase {
  const char* name;
  Bytes datagram;
  DatagramStatus expected;
};

// Frame 1 of 2 is good; frame 2 is damaged, so a partial decode would be visible.
Bytes two_frames_with_second(const Bytes& second) {
  return concat(concat(header(2), {0x81, 0x01, 0, 0, 0x01, 0x42, 0, 0, 0, 0, 0, 0, 0, 0, 0}),
                second);
}

TEST(CanEthCodec, RejectsEveryMalformedClassWholeWithItsReason) {
  const Bytes good = {0x81, 0x01, 0, 0, 0x01, 0x42, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  Bytes bad_magic = concat(header(1), good);
  bad_magic[3] = '2';
  Bytes bad_version = concat(header(1), good);
  bad_version[8] = 2;
  const std::vector<MalformedCase> cases = {
      {"empty", {}, DatagramStatus::kTooShort},
      {"9 bytes", without_last(header(1)), DatagramStatus::kTooShort},
      {"magic", bad_magic, DatagramStatus::kBadMagic},
      {"version", bad_version, DatagramStatus::kBadVersion},
      {"count 0", header(0), DatagramStatus::kBadCount},
      {"count 17", concat(header(17), good), DatagramStatus::kBadCount},
      {"one byte short", without_last(two_frames_with_second(good)), DatagramStatus::kBadLength},
      {"one byte long", concat(two_frames_with_second(good), {0}), DatagramStatus::kBadLength},
      {"count 2, one frame", concat(header(2), good), DatagramStatus::kBadLength},
      {"dlc 9", two_frames_with_second({0x82, 0x01, 0, 0, 9, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}),
       DatagramStatus::kBadDlc},
      {"dlc 255", two_frames_with_second({0x82, 0x01, 0, 0, 255, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}),
       DatagramStatus::kBadDlc},
      {"ext flag 2", two_frames_with_second({0x82, 0x01, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 2, 0}),
       DatagramStatus::kBadFlag},
      {"rtr flag 0x80",
       two_frames_with_second({0x82, 0x01, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0x80}),
       DatagramStatus::kBadFlag},
      {"standard id 0x800",
       two_frames_with_second({0x00, 0x08, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}),
       DatagramStatus::kBadId},
      {"extended id 0x20000000",
       two_frames_with_second({0x00, 0x00, 0x00, 0x20, 1, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0}),
       DatagramStatus::kBadId},
      {"socketcan flag bits in id",
       two_frames_with_second({0x81, 0x01, 0x00, 0x80, 1, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0}),
       DatagramStatus::kBadId},
  };
  for (const MalformedCase& c : cases) {
    CanFrame untouched;
    untouched.id = 0x5A5;
    std::array<CanFrame, kCanEthMaxFrames> frames;
    frames.fill(untouched);

    const DecodeResult result = decode_datagram(c.datagram, frames);

    EXPECT_EQ(result.status, c.expected) << c.name << ": " << to_string(result.status);
    EXPECT_EQ(result.count, 0U) << c.name;
    EXPECT_EQ(frames[0].id, 0x5A5U) << c.name << ": the good first frame leaked out";
  }
}

TEST(CanEthCodec, RejectsOutputBufferShorterThanTheCount) {
  const Bytes bytes = concat(header(16), kSixteenFrames);
  std::array<CanFrame, 15> frames{};

  const DecodeResult result = decode_datagram(bytes, frames);

  EXPECT_EQ(result.status, DatagramStatus::kOutputTooSmall);
  EXPECT_EQ(result.count, 0U);
}

TEST(CanEthCodec, EveryReasonHasAText) {
  for (std::size_t s = 0; s < testing::kDecodeStatusCount; ++s) {
    EXPECT_NE(to_string(static_cast<DatagramStatus>(s)), "unknown") << s;
  }
}

TEST(CanEthCodec, SeededRandomDatagramsAreAllCountedAndNeverPartiallyTrusted) {
  constexpr std::uint64_t kInputs = 100'000;

  const testing::FuzzTally tally = testing::run_caneth_fuzz(20240611, kInputs);

  EXPECT_EQ(tally.broken_promises, 0U) << tally.first_broken_promise;
  EXPECT_EQ(tally.inputs, kInputs);
  std::uint64_t counted = 0;
  for (const std::uint64_t n : tally.by_status) {
    counted += n;
  }
  EXPECT_EQ(counted, kInputs);
  // Every rejection reason the generator can provoke was seen, and so were valid datagrams.
  for (const DatagramStatus status :
       {DatagramStatus::kOk, DatagramStatus::kTooShort, DatagramStatus::kBadMagic,
        DatagramStatus::kBadVersion, DatagramStatus::kBadCount, DatagramStatus::kBadLength,
        DatagramStatus::kBadDlc, DatagramStatus::kBadFlag, DatagramStatus::kBadId}) {
    EXPECT_GT(tally.by_status[static_cast<std::size_t>(status)], 100U) << to_string(status);
  }
}

// Interoperability: Wireshark's own CAN-ETH dissector reads our datagrams the same way.
TEST(CanEthCodec, TsharkDissectsOurDatagramAsCanEth) {
  if (std::system("command -v tshark >/dev/null 2>&1 && command -v text2pcap >/dev/null 2>&1") !=
      0) {
    GTEST_SKIP() << "tshark/text2pcap not installed (deploy/test.sh installs tshark)";
  }
  std::vector<CanFrame> frames;
  for (std::uint32_t i = 0; i < 16; ++i) {
    frames.push_back(sixteen_frame(i));
  }
  const Bytes bytes = encode(frames);
  const std::string dir = ::testing::TempDir();
  const std::string hex_path = dir + "caneth_codec_test.hex";
  const std::string pcap_path = dir + "caneth_codec_test.pcap";
  {
    std::ofstream hex(hex_path);
    for (std::size_t i = 0; i < bytes.size(); ++i) {
      if (i % 16 == 0) {
        char offset[32];
        std::snprintf(offset, sizeof(offset), "%s%06zx", i == 0 ? "" : "\n", i);
        hex << offset;
      }
      char byte[8];
      std::snprintf(byte, sizeof(byte), " %02x", static_cast<unsigned>(bytes[i]));
      hex << byte;
    }
    hex << "\n";
  }
  const std::string command =
      "text2pcap -q -u 40000,11898 " + hex_path + " " + pcap_path + " >/dev/null 2>&1 && " +
      "tshark -r " + pcap_path + " -d udp.port==11898,caneth -T fields -E 'separator=|' " +
      "-e caneth.frames -e can.id -e can.len -e can.flags.xtd -e can.flags.rtr 2>/dev/null";
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string output;
  char chunk[1024];
  while (std::fgets(chunk, sizeof(chunk), pipe) != nullptr) {
    output += chunk;
  }
  ASSERT_EQ(pclose(pipe), 0) << output;

  // One line: the frame count, then each field's 16 values separated by commas.
  std::string ids, lengths, extended, rtr;
  for (const CanFrame& frame : frames) {
    char id[16];
    std::snprintf(id, sizeof(id), "0x%08x", frame.id);
    const char* comma = ids.empty() ? "" : ",";
    ids += comma + std::string(id);
    lengths += comma + std::to_string(frame.dlc);
    extended += comma + std::string(frame.extended ? "1" : "0");
    rtr += comma + std::string(frame.rtr ? "1" : "0");
  }
  EXPECT_EQ(output, "16|" + ids + "|" + lengths + "|" + extended + "|" + rtr + "\n");
}

}  // namespace
}  // namespace mrac::can
