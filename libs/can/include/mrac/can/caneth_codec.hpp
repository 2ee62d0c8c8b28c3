#pragma once
/// The CAN-ETH datagram format (ProconX CAN-ETH, dissected by Wireshark as `caneth`), pure:
///   offset 0   8 bytes  magic "ISO11898"
///   offset 8   1 byte   version, 1
///   offset 9   1 byte   frame count n, 1-16
///   offset 10  n * 15 bytes, one per frame:
///     +0  u32 little-endian CAN id (11 or 29 bits, no flag bits)
///     +4  u8  DLC, 0-8
///     +5  8 bytes data, zero padded after DLC bytes (zero for RTR)
///     +13 u8  extended-id flag, 0 or 1
///     +14 u8  RTR flag, 0 or 1
/// Nothing may follow the last frame (the reserved options field is rejected).
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "mrac/can/can_frame.hpp"

namespace mrac::can {

inline constexpr std::array<std::uint8_t, 8> kCanEthMagic = {'I', 'S', 'O', '1',
                                                             '1', '8', '9', '8'};
inline constexpr std::uint8_t kCanEthVersion = 1;
inline constexpr std::size_t kCanEthHeaderBytes = 10;
inline constexpr std::size_t kCanEthFrameBytes = 15;
inline constexpr std::size_t kCanEthMaxFrames = 16;
inline constexpr std::size_t kCanEthMaxDatagramBytes =
    kCanEthHeaderBytes + kCanEthMaxFrames * kCanEthFrameBytes;
/// The UDP port Wireshark associates with CAN-ETH.
inline constexpr std::uint16_t kCanEthDefaultPort = 11898;

/// Size in bytes of a datagram that carries `frame_count` frames.
constexpr std::size_t caneth_datagram_bytes(std::size_t frame_count) {
  return kCanEthHeaderBytes + frame_count * kCanEthFrameBytes;
}

/// Why a datagram was rejected. Any reason rejects the whole datagram.
enum class DatagramStatus : std::uint8_t {
  kOk,
  kTooShort,        ///< shorter than the 10-byte header
  kBadMagic,        ///< does not start with "ISO11898"
  kBadVersion,      ///< version byte is not 1
  kBadCount,        ///< frame count is 0 or more than 16
  kBadLength,       ///< length is not 10 + 15 * count
  kBadDlc,          ///< a DLC above 8
  kBadFlag,         ///< an extended or RTR flag byte that is neither 0 nor 1
  kBadId,           ///< an id that does not fit 11 bits (standard) or 29 bits (extended)
  kOutputTooSmall,  ///< the caller's frame buffer is shorter than the frame count
};

std::string_view to_string(DatagramStatus status) noexcept;

struct DecodeResult {
  DatagramStatus status = DatagramStatus::kOk;
  std::size_t count = 0;  ///< frames written to `out`; 0 unless status is kOk
};

/// Writes one datagram carrying `frames` into `out` and returns its length in bytes.
/// Returns 0 (and writes nothing) when `frames` is empty or longer than 16, when a frame is
/// invalid or an error frame (CAN-ETH cannot carry those), or when `out` is too short.
/// Real-time: no allocation, locks or I/O.
std::size_t encode_datagram(std::span<const CanFrame> frames, std::span<std::uint8_t> out) noexcept;

/// Checks a whole datagram and, only if every byte of it is valid, writes its frames to `out`.
/// Data bytes after the DLC (and all data of an RTR frame) come out as zeros.
/// Real-time: no allocation, locks or I/O.
DecodeResult decode_datagram(std::span<const std::uint8_t> datagram,
                             std::span<CanFrame> out) noexcept;

}  // namespace mrac::can
