#pragma once
// A seeded end-to-end fuzz harness for the receive path: random, mutated CAN-ETH datagrams go
// through the CAN-ETH decoder, and every frame it accepts goes through every CiA 301/402
// decoder, a SimulatedDrive and a DriveProxy. Promises checked: an accepted CAN-ETH datagram
// holds only valid classic frames; a frame a CiA decoder accepts re-encodes to the same id,
// DLC and payload (where the codec is one-to-one); the drive and the proxy count every frame
// once and the drive only ever sends well-formed frames. Shared by cia_fuzz (10^6+ inputs, not
// in ctest) and cia_fuzz_test (10^5, in ctest). tests/unit/can/caneth_fuzz* and
// tests/unit/drive/drive_fuzz_test cover each layer alone.
#include <algorithm>
#include <array>
#include <cstdint>
#include <random>
#include <span>
#include <string>

#include "mrac/can/caneth_codec.hpp"
#include "mrac/drive/cia301.hpp"
#include "mrac/drive/drive_proxy.hpp"
#include "mrac/drive/pdo.hpp"
#include "mrac/drive/sdo.hpp"
#include "mrac/drive_sim/simulated_drive.hpp"

namespace mrac::fuzz {

struct CiaFuzzTally {
  std::uint64_t datagrams = 0;
  std::uint64_t datagrams_accepted = 0;
  std::uint64_t frames = 0;           ///< frames of accepted datagrams
  std::uint64_t frames_decoded = 0;   ///< accepted by at least one CiA decoder
  std::uint64_t drive_tx_frames = 0;  ///< sent by the drive, fed to the proxy
  std::uint64_t broken_promises = 0;
  std::string first_broken_promise;
};

class CiaFuzz {
 public:
  explicit CiaFuzz(std::uint64_t seed)
      : rng_(seed), drive_(make_drive()), proxy_(kNode, drive::Mapping::kDefault) {
    drive_.tick(0);
    drive_.handle(drive::encode_nmt(drive::NmtCommand::kStart, 0), 0);
  }

  /// Runs `count` datagrams; the tally so far.
  const CiaFuzzTally& run(std::uint64_t count) {
    for (std::uint64_t i = 0; i < count; ++i) {
      one_datagram();
    }
    finish_counts();
    return tally_;
  }

 private:
  static constexpr std::uint8_t kNode = 2;
  static constexpr std::int64_t kMs = 1'000'000;

  static drive::SimulatedDrive make_drive() {
    drive::SimulatedDriveConfig config;
    config.node_id = kNode;
    config.position_min_counts = -1'000'000;
    config.position_max_counts = 1'000'000;
    return *drive::SimulatedDrive::create(config);
  }

  std::uint32_t pick(std::uint32_t n) { return static_cast<std::uint32_t>(rng_() % n); }

  can::CanFrame random_frame() {
    static constexpr std::uint32_t kIds[] = {0x000, 0x080, 0x082, 0x182, 0x282, 0x202, 0x302,
                                             0x582, 0x602, 0x702, 0x77F, 0x180, 0x201, 0x7FF};
    can::CanFrame f;
    f.id = pick(100) < 80 ? kIds[pick(std::size(kIds))] : pick(0x800);
    f.dlc = static_cast<std::uint8_t>(pick(9));
    for (auto& b : f.data) {
      b = static_cast<std::uint8_t>(pick(256));
    }
    if (pick(100) < 2) {
      f.extended = true;
      f.id = pick(1U << 29U);
    }
    return f;
  }

  void broken(const std::string& what) {
    if (tally_.broken_promises++ == 0) {
      tally_.first_broken_promise = what;
    }
  }

  static bool same_payload(const can::CanFrame& a, const can::CanFrame& b) {
    return a.id == b.id && a.dlc == b.dlc &&
           std::equal(a.data.begin(), a.data.begin() + a.dlc, b.data.begin());
  }

  void one_datagram() {
    std::array<can::CanFrame, can::kCanEthMaxFrames> frames{};
    const std::size_t n = 1 + pick(static_cast<std::uint32_t>(can::kCanEthMaxFrames));
    for (std::size_t i = 0; i < n; ++i) {
      frames[i] = random_frame();
    }
    std::array<std::uint8_t, can::kCanEthMaxDatagramBytes> bytes{};
    std::size_t size =
        can::encode_datagram(std::span<const can::CanFrame>(frames.data(), n), bytes);
    const std::uint32_t mutation = pick(100);
    if (mutation < 30 && size > 0) {  // flip bytes
      for (std::uint32_t k = 0, flips = 1 + pick(4); k < flips; ++k) {
        bytes[pick(static_cast<std::uint32_t>(size))] ^= static_cast<std::uint8_t>(1 + pick(255));
      }
    } else if (mutation < 40) {  // truncate or extend
      size = pick(static_cast<std::uint32_t>(bytes.size()) + 1);
    } else if (mutation < 45) {  // random bytes
      size = pick(static_cast<std::uint32_t>(bytes.size()) + 1);
      for (std::size_t k = 0; k < size; ++k) {
        bytes[k] = static_cast<std::uint8_t>(pick(256));
      }
    }
    std::array<can::CanFrame, can::kCanEthMaxFrames> decoded{};
    const can::DecodeResult result =
        can::decode_datagram(std::span<const std::uint8_t>(bytes.data(), size), decoded);
    ++tally_.datagrams;
    if (result.status != can::DatagramStatus::kOk) {
      return;
    }
    ++tally_.datagrams_accepted;
    for (std::size_t i = 0; i < result.count; ++i) {
      if (!can::is_valid(decoded[i]) || decoded[i].error) {
        broken("an accepted CAN-ETH datagram holds an invalid frame");
      }
      one_frame(decoded[i]);
    }
  }

  void one_frame(const can::CanFrame& f) {
    using drive::DecodeStatus;
    ++tally_.frames;
    bool any = false;
    const auto expect_same = [&](const can::CanFrame& again, const char* what) {
      any = true;
      if (!same_payload(again, f)) {
        broken(std::string(what) + " accepted a frame that does not re-encode to itself");
      }
    };
    drive::NmtMessage nmt;
    if (drive::decode_nmt(f, nmt) == DecodeStatus::kOk) {
      expect_same(drive::encode_nmt(nmt.command, nmt.node_id), "decode_nmt");
    }
    if (drive::decode_sync(f) == DecodeStatus::kOk) {
      expect_same(drive::encode_sync(), "decode_sync");
    }
    drive::Heartbeat heartbeat;
    if (drive::decode_heartbeat(f, heartbeat) == DecodeStatus::kOk) {
      expect_same(drive::encode_heartbeat(heartbeat.node_id, heartbeat.state), "decode_heartbeat");
    }
    drive::Emcy emcy;
    if (drive::decode_emcy(f, emcy) == DecodeStatus::kOk) {
      expect_same(drive::encode_emcy(emcy), "decode_emcy");
    }
    drive::Tpdo1 tpdo1;
    if (drive::decode_tpdo1(f, kNode, tpdo1) == DecodeStatus::kOk) {
      expect_same(drive::encode_tpdo1(kNode, tpdo1), "decode_tpdo1");
    }
    drive::Tpdo2 tpdo2;
    if (drive::decode_tpdo2(f, kNode, tpdo2) == DecodeStatus::kOk) {
      expect_same(drive::encode_tpdo2(kNode, tpdo2), "decode_tpdo2");
    }
    drive::Rpdo1 rpdo1;
    if (drive::decode_rpdo1(f, kNode, rpdo1) == DecodeStatus::kOk) {
      bool clamped = false;
      drive::clamp_voltage_mv(rpdo1.target_voltage_mv, clamped);
      any = true;
      if (!clamped && !same_payload(drive::encode_rpdo1(kNode, rpdo1), f)) {
        broken("decode_rpdo1 accepted a frame that does not re-encode to itself");
      }
    }
    std::uint16_t controlword = 0;
    if (drive::decode_controlword_rpdo(f, kNode, controlword) == DecodeStatus::kOk) {
      expect_same(drive::encode_controlword_rpdo(kNode, controlword), "decode_controlword_rpdo");
    }
    std::int16_t voltage_mv = 0;
    any = drive::decode_packed_rpdo(f, kNode, voltage_mv) == DecodeStatus::kOk || any;
    drive::PackedTpdo packed;
    any = drive::decode_packed_tpdo(f, kNode, packed) == DecodeStatus::kOk || any;
    drive::SdoRequest request;
    if (drive::decode_sdo_request(f, kNode, request) == DecodeStatus::kOk) {
      any = true;
      if (f.dlc != 8 || request.size_bytes > 4) {
        broken("decode_sdo_request accepted a malformed request");
      }
    }
    drive::SdoResponse response;
    if (drive::decode_sdo_response(f, kNode, response) == DecodeStatus::kOk) {
      any = true;
      if (f.dlc != 8 || response.size_bytes > 4) {
        broken("decode_sdo_response accepted a malformed response");
      }
    }
    tally_.frames_decoded += any ? 1 : 0;

    now_ns_ += kMs;
    drive_.handle(f, now_ns_);
    proxy_.handle(f, now_ns_);
    ++frames_to_proxy_;
    if (tally_.frames % 10 == 0) {
      drive_.tick(now_ns_);
      drive_.on_sync({static_cast<std::int32_t>(tally_.frames), 10.0, drive_.voltage_v(), 0.1},
                     now_ns_);
      proxy_.close_cycle();
    }
    for (const can::CanFrame& out : drive_.tx_frames()) {
      if (out.extended || out.rtr || out.error || out.dlc > 8) {
        broken("the drive sent a malformed frame");
      }
      proxy_.handle(out, now_ns_);
      ++frames_to_proxy_;
      ++tally_.drive_tx_frames;
    }
    drive_.clear_tx_frames();
  }

  void finish_counts() {
    if (drive_.rx_counters().total() < tally_.frames) {
      broken("the drive did not count every frame");
    }
    if (proxy_.rx_counters().total() != frames_to_proxy_) {
      broken("the proxy did not count every frame");
    }
  }

  std::mt19937_64 rng_;
  drive::SimulatedDrive drive_;
  drive::DriveProxy proxy_;
  std::int64_t now_ns_ = 0;
  std::uint64_t frames_to_proxy_ = 0;
  CiaFuzzTally tally_;
};

}  // namespace mrac::fuzz
