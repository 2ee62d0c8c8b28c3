#pragma once
// A seeded harness for the CAN-ETH decoder: mutated valid datagrams, truncations, extensions
// and random bytes. Each input is decoded and the decoder's promises are checked: a valid
// result is a well-formed datagram whose frames re-encode to the same bytes (padding aside),
// and a rejection writes nothing. Shared by the unit test (10^5 inputs) and caneth_fuzz (10^6+).
#include <algorithm>
#include <array>
#include <cstdint>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "mrac/can/caneth_codec.hpp"

namespace mrac::can::testing {

inline constexpr std::size_t kDecodeStatusCount = 10;

struct FuzzTally {
  std::uint64_t inputs = 0;
  std::uint64_t frames = 0;  ///< frames in accepted datagrams
  std::array<std::uint64_t, kDecodeStatusCount> by_status{};
  std::uint64_t broken_promises = 0;
  std::string first_broken_promise;
};

/// Decodes `input`, counts the outcome and checks the decoder's promises.
inline void check_datagram(std::span<const std::uint8_t> input, FuzzTally& tally) {
  CanFrame sentinel;
  sentinel.id = 0xDEAD;
  sentinel.dlc = 0xEE;
  std::array<CanFrame, kCanEthMaxFrames> frames;
  frames.fill(sentinel);
  const DecodeResult result = decode_datagram(input, frames);
  ++tally.inputs;
  ++tally.by_status.at(static_cast<std::size_t>(result.status));
  std::string broken;
  if (result.status != DatagramStatus::kOk) {
    const bool untouched = std::all_of(frames.begin(), frames.end(), [](const CanFrame& frame) {
      return frame.id == 0xDEAD && frame.dlc == 0xEE;
    });
    if (result.count != 0 || !untouched) {
      broken = "a rejected datagram produced frames";
    }
  } else {
    tally.frames += result.count;
    std::array<std::uint8_t, kCanEthMaxDatagramBytes> again{};
    const std::span<const CanFrame> decoded(frames.data(), result.count);
    const std::size_t size = encode_datagram(decoded, again);
    if (result.count == 0 || result.count > kCanEthMaxFrames ||
        input.size() != caneth_datagram_bytes(result.count) || size != input.size()) {
      broken = "an accepted datagram has the wrong size or count";
    }
    for (std::size_t i = 0; broken.empty() && i < result.count; ++i) {
      const CanFrame& frame = frames[i];
      if (!is_valid(frame) || frame.error) {
        broken = "an accepted datagram holds an invalid frame";
      }
      // Bytes 5 + dlc .. 12 are padding (all of 5..12 for RTR); every other byte must match.
      const std::size_t base = kCanEthHeaderBytes + i * kCanEthFrameBytes;
      const std::size_t data_end = 5 + (frame.rtr ? 0U : frame.dlc);
      for (std::size_t k = 0; k < kCanEthFrameBytes && broken.empty(); ++k) {
        const bool padding = k >= data_end && k < 13;
        if (!padding && again[base + k] != input[base + k]) {
          broken = "re-encoding an accepted frame changed byte " + std::to_string(base + k);
        }
      }
    }
  }
  if (!broken.empty()) {
    if (tally.broken_promises++ == 0) {
      tally.first_broken_promise = broken;
    }
  }
}

/// Runs `count` generated inputs through the decoder.
inline FuzzTally run_caneth_fuzz(std::uint64_t seed, std::uint64_t count) {
  std::mt19937_64 rng(seed);
  auto below = [&rng](std::uint64_t n) { return n == 0 ? 0 : rng() % n; };
  FuzzTally tally;
  std::vector<std::uint8_t> input;
  input.reserve(512);
  std::array<CanFrame, kCanEthMaxFrames> frames;
  std::array<std::uint8_t, kCanEthMaxDatagramBytes> valid{};
  for (std::uint64_t n = 0; n < count; ++n) {
    const std::size_t frame_count = 1 + below(kCanEthMaxFrames);
    for (std::size_t i = 0; i < frame_count; ++i) {
      CanFrame& frame = frames[i];
      frame = CanFrame{};
      frame.extended = below(2) == 1;
      frame.id = static_cast<std::uint32_t>(
          below(frame.extended ? kMaxExtendedId + 1ULL : kMaxStandardId + 1ULL));
      frame.rtr = below(8) == 0;
      frame.dlc = static_cast<std::uint8_t>(below(kMaxDlc + 1ULL));
      for (auto& byte : frame.data) {
        byte = static_cast<std::uint8_t>(rng());
      }
    }
    const std::size_t size =
        encode_datagram(std::span<const CanFrame>(frames.data(), frame_count), valid);
    input.assign(valid.begin(), valid.begin() + static_cast<std::ptrdiff_t>(size));
    const std::uint64_t kind = below(8);
    if (kind == 0) {
      // Left valid: must be accepted.
      const auto before = tally.by_status[0];
      check_datagram(input, tally);
      if (tally.by_status[0] == before && tally.broken_promises++ == 0) {
        tally.first_broken_promise = "a valid datagram was rejected";
      }
      continue;
    }
    if (kind == 1) {
      input.resize(below(300));
      std::generate(input.begin(), input.end(),
                    [&rng] { return static_cast<std::uint8_t>(rng()); });
    }
    const std::uint64_t mutations = 1 + below(4);
    for (std::uint64_t m = 0; m < mutations; ++m) {
      switch (below(6)) {
        case 0:  // one byte anywhere
          if (!input.empty()) {
            input[below(input.size())] = static_cast<std::uint8_t>(rng());
          }
          break;
        case 1:  // one bit anywhere
          if (!input.empty()) {
            input[below(input.size())] ^= static_cast<std::uint8_t>(1U << below(8));
          }
          break;
        case 2:  // truncate
          input.resize(below(input.size() + 1));
          break;
        case 3:  // extend
          for (std::uint64_t extra = 1 + below(20); extra > 0; --extra) {
            input.push_back(static_cast<std::uint8_t>(rng()));
          }
          break;
        case 4:  // the frame count
          if (input.size() > 9) {
            input[9] = static_cast<std::uint8_t>(below(20));
          }
          break;
        default:  // a DLC or flag byte of some frame
          if (input.size() > kCanEthHeaderBytes + kCanEthFrameBytes) {
            const std::size_t frame =
                below((input.size() - kCanEthHeaderBytes) / kCanEthFrameBytes);
            const std::size_t field = std::array<std::size_t, 4>{4, 13, 14, 3}[below(4)];
            input[kCanEthHeaderBytes + frame * kCanEthFrameBytes + field] =
                static_cast<std::uint8_t>(below(4) == 0 ? rng() : below(10));
          }
          break;
      }
    }
    check_datagram(input, tally);
  }
  return tally;
}

}  // namespace mrac::can::testing
