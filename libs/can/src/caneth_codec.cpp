#include "mrac/can/caneth_codec.hpp"

#include <algorithm>

namespace mrac::can {
namespace {

constexpr std::size_t kIdOffset = 0;
constexpr std::size_t kDlcOffset = 4;
constexpr std::size_t kDataOffset = 5;
constexpr std::size_t kExtendedOffset = 13;
constexpr std::size_t kRtrOffset = 14;
constexpr std::size_t kVersionOffset = 8;
constexpr std::size_t kCountOffset = 9;

std::uint32_t read_u32_le(const std::uint8_t* bytes) noexcept {
  return static_cast<std::uint32_t>(bytes[0]) | (static_cast<std::uint32_t>(bytes[1]) << 8) |
         (static_cast<std::uint32_t>(bytes[2]) << 16) |
         (static_cast<std::uint32_t>(bytes[3]) << 24);
}

void write_u32_le(std::uint32_t value, std::uint8_t* bytes) noexcept {
  for (std::size_t i = 0; i < 4; ++i) {
    bytes[i] = static_cast<std::uint8_t>(value >> (8 * i));
  }
}

DatagramStatus check_frame(const std::uint8_t* bytes) noexcept {
  const std::uint8_t extended = bytes[kExtendedOffset];
  const std::uint8_t rtr = bytes[kRtrOffset];
  if (bytes[kDlcOffset] > kMaxDlc) {
    return DatagramStatus::kBadDlc;
  }
  if (extended > 1 || rtr > 1) {
    return DatagramStatus::kBadFlag;
  }
  const std::uint32_t id = read_u32_le(bytes + kIdOffset);
  if (id > (extended == 1 ? kMaxExtendedId : kMaxStandardId)) {
    return DatagramStatus::kBadId;
  }
  return DatagramStatus::kOk;
}

CanFrame read_frame(const std::uint8_t* bytes) noexcept {
  CanFrame frame;
  frame.id = read_u32_le(bytes + kIdOffset);
  frame.dlc = bytes[kDlcOffset];
  frame.extended = bytes[kExtendedOffset] == 1;
  frame.rtr = bytes[kRtrOffset] == 1;
  if (!frame.rtr) {
    std::copy_n(bytes + kDataOffset, frame.dlc, frame.data.begin());
  }
  return frame;
}

}  // namespace

std::string_view to_string(DatagramStatus status) noexcept {
  switch (status) {
    case DatagramStatus::kOk:
      return "ok";
    case DatagramStatus::kTooShort:
      return "shorter than the CAN-ETH header";
    case DatagramStatus::kBadMagic:
      return "magic is not ISO11898";
    case DatagramStatus::kBadVersion:
      return "version is not 1";
    case DatagramStatus::kBadCount:
      return "frame count is not in 1-16";
    case DatagramStatus::kBadLength:
      return "length does not match the frame count";
    case DatagramStatus::kBadDlc:
      return "DLC above 8";
    case DatagramStatus::kBadFlag:
      return "flag byte is neither 0 nor 1";
    case DatagramStatus::kBadId:
      return "id does not fit its format";
    case DatagramStatus::kOutputTooSmall:
      return "frame buffer too small";
  }
  return "unknown";
}

std::size_t encode_datagram(std::span<const CanFrame> frames,
                            std::span<std::uint8_t> out) noexcept {
  const std::size_t bytes = caneth_datagram_bytes(frames.size());
  if (frames.empty() || frames.size() > kCanEthMaxFrames || out.size() < bytes) {
    return 0;
  }
  const bool all_valid = std::all_of(frames.begin(), frames.end(), [](const CanFrame& frame) {
    return is_valid(frame) && !frame.error;
  });
  if (!all_valid) {
    return 0;
  }
  std::copy(kCanEthMagic.begin(), kCanEthMagic.end(), out.begin());
  out[kVersionOffset] = kCanEthVersion;
  out[kCountOffset] = static_cast<std::uint8_t>(frames.size());
  std::uint8_t* cursor = out.data() + kCanEthHeaderBytes;
  for (const CanFrame& frame : frames) {
    std::fill_n(cursor, kCanEthFrameBytes, std::uint8_t{0});
    write_u32_le(frame.id, cursor + kIdOffset);
    cursor[kDlcOffset] = frame.dlc;
    if (!frame.rtr) {
      std::copy_n(frame.data.begin(), frame.dlc, cursor + kDataOffset);
    }
    cursor[kExtendedOffset] = frame.extended ? 1 : 0;
    cursor[kRtrOffset] = frame.rtr ? 1 : 0;
    cursor += kCanEthFrameBytes;
  }
  return bytes;
}

DecodeResult decode_datagram(std::span<const std::uint8_t> datagram,
                             std::span<CanFrame> out) noexcept {
  if (datagram.size() < kCanEthHeaderBytes) {
    return {DatagramStatus::kTooShort, 0};
  }
  if (!std::equal(kCanEthMagic.begin(), kCanEthMagic.end(), datagram.begin())) {
    return {DatagramStatus::kBadMagic, 0};
  }
  if (datagram[kVersionOffset] != kCanEthVersion) {
    return {DatagramStatus::kBadVersion, 0};
  }
  const std::size_t count = datagram[kCountOffset];
  if (count == 0 || count > kCanEthMaxFrames) {
    return {DatagramStatus::kBadCount, 0};
  }
  if (datagram.size() != caneth_datagram_bytes(count)) {
    return {DatagramStatus::kBadLength, 0};
  }
  const std::uint8_t* first = datagram.data() + kCanEthHeaderBytes;
  for (std::size_t i = 0; i < count; ++i) {
    const DatagramStatus status = check_frame(first + i * kCanEthFrameBytes);
    if (status != DatagramStatus::kOk) {
      return {status, 0};
    }
  }
  if (out.size() < count) {
    return {DatagramStatus::kOutputTooSmall, 0};
  }
  for (std::size_t i = 0; i < count; ++i) {
    out[i] = read_frame(first + i * kCanEthFrameBytes);
  }
  return {DatagramStatus::kOk, count};
}

}  // namespace mrac::can
