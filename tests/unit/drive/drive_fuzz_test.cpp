// 10^5 seeded random frames into every decoder, a SimulatedDrive, a DriveProxy and an SdoClient:
// no crash, every frame accounted for, every malformed one counted by kind.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>

#include "mrac/drive/cia301.hpp"
#include "mrac/drive/drive_proxy.hpp"
#include "mrac/drive/pdo.hpp"
#include "mrac/drive/sdo.hpp"
#include "mrac/drive/sdo_client.hpp"
#include "mrac/drive_sim/simulated_drive.hpp"

namespace mrac::drive {
namespace {

constexpr int kFrames = 100'000;
constexpr std::uint8_t kNode = 2;
constexpr std::int64_t kMs = 1'000'000;

class FrameSource {
 public:
  explicit FrameSource(std::uint64_t seed) : rng_(seed) {}

  CanFrame next() {
    static constexpr std::uint32_t kInteresting[] = {
        0x000, 0x080, 0x082, 0x182, 0x200, 0x202, 0x282, 0x582, 0x602, 0x702, 0x77F, 0x603, 0x201};
    CanFrame f;
    if (percent() < 75) {
      f.id = kInteresting[pick(std::size(kInteresting))];
    } else {
      f.id = static_cast<std::uint32_t>(pick(0x800));
    }
    f.dlc = static_cast<std::uint8_t>(pick(percent() < 3 ? 16 : 9));  // some DLC > 8
    for (auto& byte : f.data) {
      byte = static_cast<std::uint8_t>(pick(256));
    }
    if (percent() < 20) {  // plausible first bytes: NMT commands, SDO specifiers
      static constexpr std::uint8_t kFirst[] = {0x01, 0x02, 0x80, 0x81, 0x82, 0x40,
                                                0x23, 0x2B, 0x2F, 0x05, 0x7F, 0x0F};
      f.data[0] = kFirst[pick(std::size(kFirst))];
      f.data[1] = static_cast<std::uint8_t>(pick(3));
    }
    f.extended = percent() < 2;
    f.rtr = percent() < 2;
    f.error = percent() < 1;
    if (f.extended && percent() < 50) {
      f.id = static_cast<std::uint32_t>(pick(0x20000000));
    }
    return f;
  }

 private:
  std::size_t pick(std::size_t n) {
    return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_);
  }
  std::size_t percent() { return pick(100); }

  std::mt19937_64 rng_;
};

bool classic(const CanFrame& f) { return !f.extended && !f.rtr && !f.error && f.dlc <= 8; }

// Same id, DLC and payload bytes (bytes beyond the DLC are padding).
bool same_payload(const CanFrame& a, const CanFrame& b) {
  return a.id == b.id && a.dlc == b.dlc &&
         std::equal(a.data.begin(), a.data.begin() + a.dlc, b.data.begin());
}

TEST(DecoderFuzz, EveryAcceptedFrameReEncodesToItself) {
  FrameSource source(20240611);
  int accepted = 0;
  for (int i = 0; i < kFrames; ++i) {
    const CanFrame f = source.next();
    const bool valid_frame = classic(f);
    NmtMessage nmt;
    if (decode_nmt(f, nmt) == DecodeStatus::kOk) {
      ASSERT_TRUE(valid_frame);
      ASSERT_TRUE(same_payload(encode_nmt(nmt.command, nmt.node_id), f));
      ++accepted;
    }
    if (decode_sync(f) == DecodeStatus::kOk) {
      ASSERT_TRUE(same_payload(encode_sync(), f));
      ++accepted;
    }
    Heartbeat heartbeat;
    if (decode_heartbeat(f, heartbeat) == DecodeStatus::kOk) {
      ASSERT_TRUE(same_payload(encode_heartbeat(heartbeat.node_id, heartbeat.state), f));
      ++accepted;
    }
    Emcy emcy;
    if (decode_emcy(f, emcy) == DecodeStatus::kOk) {
      ASSERT_TRUE(same_payload(encode_emcy(emcy), f));
      ++accepted;
    }
    Rpdo1 rpdo1;
    if (decode_rpdo1(f, kNode, rpdo1) == DecodeStatus::kOk) {
      ASSERT_EQ(f.dlc, 4);
      bool clamped = false;
      clamp_voltage_mv(rpdo1.target_voltage_mv, clamped);
      ASSERT_TRUE(clamped || same_payload(encode_rpdo1(kNode, rpdo1), f));
      ++accepted;
    }
    Tpdo1 tpdo1;
    if (decode_tpdo1(f, kNode, tpdo1) == DecodeStatus::kOk) {
      ASSERT_TRUE(same_payload(encode_tpdo1(kNode, tpdo1), f));
      ++accepted;
    }
    Tpdo2 tpdo2;
    if (decode_tpdo2(f, kNode, tpdo2) == DecodeStatus::kOk) {
      ASSERT_TRUE(same_payload(encode_tpdo2(kNode, tpdo2), f));
      ++accepted;
    }
    std::int16_t voltage_mv = 0;
    if (decode_packed_rpdo(f, kNode, voltage_mv) == DecodeStatus::kOk) {
      ASSERT_EQ(f.id, kPackedRpdoCobId);
      ASSERT_EQ(voltage_mv, static_cast<std::int16_t>(f.data[2] | (f.data[3] << 8)));
      ++accepted;
    }
    std::uint16_t controlword = 0;
    if (decode_controlword_rpdo(f, kNode, controlword) == DecodeStatus::kOk) {
      ASSERT_TRUE(same_payload(encode_controlword_rpdo(kNode, controlword), f));
      ++accepted;
    }
    PackedTpdo packed;
    if (decode_packed_tpdo(f, kNode, packed) == DecodeStatus::kOk) {
      ASSERT_EQ(packed.velocity_counts_s % kPackedVelocityLsb_counts_s, 0);
      ++accepted;
    }
    SdoRequest request;
    if (decode_sdo_request(f, kNode, request) == DecodeStatus::kOk) {
      ASSERT_EQ(f.dlc, 8);
      ASSERT_LE(request.size_bytes, 4);
      ++accepted;
    }
    SdoResponse response;
    if (decode_sdo_response(f, kNode, response) == DecodeStatus::kOk) {
      ASSERT_EQ(f.dlc, 8);
      ASSERT_GE(response.size_bytes, response.type == SdoResponseType::kUploadData ? 1 : 0);
      ++accepted;
    }
  }
  EXPECT_GT(accepted, 1000);  // the source does reach the accepting paths
}

TEST(SimulatedDriveFuzz, CountsEveryFrameAndEveryMalformedOneByKind) {
  auto config = SimulatedDriveConfig{};
  config.node_id = kNode;
  config.position_min_counts = -1'000'000;
  config.position_max_counts = 1'000'000;
  auto created = SimulatedDrive::create(config);
  ASSERT_TRUE(created.has_value());
  SimulatedDrive drive = *created;
  DriveProxy proxy(kNode, Mapping::kDefault);
  SdoClient client(kNode, 50 * kMs);
  drive.tick(0);
  drive.handle(encode_nmt(NmtCommand::kStart, 0), 0);
  drive.handle(encode_sdo_request(kNode, {SdoRequestType::kDownload, 0x1016, 1,
                                          (0x7FU << 16U) | 100U, 4, SdoAbortCode::kNone}),
               0);
  const RxCounters before = drive.rx_counters();

  FrameSource source(7);
  std::uint64_t not_classic = 0;
  std::uint64_t wrong_dlc_min = 0;
  std::uint64_t heartbeat_wrong_dlc = 0;
  std::uint64_t bad_nmt = 0;
  std::uint64_t results[5] = {};
  std::int64_t now_ns = 0;
  std::uint64_t delivered = 0;
  for (int i = 0; i < kFrames; ++i) {
    const CanFrame f = source.next();
    if (!classic(f)) {
      ++not_classic;
    } else if ((f.id == 0x000 && f.dlc != 2) || (f.id == 0x602 && f.dlc != 8) ||
               (f.id == 0x202 && f.dlc != 4)) {
      ++wrong_dlc_min;
    } else if (f.id == 0x77F && f.dlc != 1) {
      ++heartbeat_wrong_dlc;
    } else if (f.id == 0x000 && f.dlc == 2 &&
               (f.data[1] > 127 || (f.data[0] != 0x01 && f.data[0] != 0x02 && f.data[0] != 0x80 &&
                                    f.data[0] != 0x81 && f.data[0] != 0x82))) {
      ++bad_nmt;
    }
    now_ns += kMs;
    ++results[static_cast<int>(drive.handle(f, now_ns))];
    proxy.handle(f, now_ns);
    client.handle(f);
    if (i % 10 == 0) {
      drive.tick(now_ns);
      drive.on_sync({static_cast<std::int32_t>(i), 10.0, drive.voltage_v(), 0.1}, now_ns);
      proxy.close_cycle();
      if (!client.busy()) {
        client.read(0x6064, 0, now_ns);
      }
      client.tick(now_ns);
    }
    for (const CanFrame& out : drive.tx_frames()) {
      ASSERT_TRUE(classic(out));  // the drive only ever sends well-formed frames
      proxy.handle(out, now_ns);
      ++delivered;
    }
    drive.clear_tx_frames();
  }

  const RxCounters& c = drive.rx_counters();
  EXPECT_EQ(c.total() - before.total(), static_cast<std::uint64_t>(kFrames));
  EXPECT_EQ(c.accepted - before.accepted, results[0]);
  EXPECT_EQ(c.ignored - before.ignored, results[1]);
  EXPECT_EQ(c.not_classic - before.not_classic, not_classic);
  EXPECT_GE(c.wrong_dlc - before.wrong_dlc, wrong_dlc_min);
  EXPECT_LE(c.wrong_dlc - before.wrong_dlc, wrong_dlc_min + heartbeat_wrong_dlc);
  EXPECT_GE(c.bad_content - before.bad_content, bad_nmt);
  EXPECT_GT(wrong_dlc_min, 1000u);
  EXPECT_GT(bad_nmt, 100u);
  EXPECT_EQ(drive.tx_dropped(), 0u);
  EXPECT_EQ(proxy.rx_counters().total(), static_cast<std::uint64_t>(kFrames) + delivered);
  EXPECT_EQ(client.rx_counters().total(), static_cast<std::uint64_t>(kFrames));
  EXPECT_GT(delivered, 5'000u);
}

}  // namespace
}  // namespace mrac::drive
