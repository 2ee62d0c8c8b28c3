#pragma once
/// The two PDO mappings between the gateway and the drives (docs/can-protocol.md). All values
/// are little-endian; positive voltage drives the joint towards increasing encoder counts.
///
/// Default mapping, per drive n:
///   RPDO1 0x200+n (DLC 4): controlword u16 (0x6040), target voltage i16 mV (clamped to +-5000)
///   TPDO1 0x180+n (DLC 8): statusword u16 (0x6041), position i32 counts (0x6064), voltage i16 mV
///   TPDO2 0x280+n (DLC 6): velocity i32 counts/s (0x606C), motor current i16 mA
/// Packed mapping, for 1 kHz on a 1 Mbit/s bus:
///   RPDO  0x200   (DLC 8): four target voltages i16 mV, joint n in bytes 2(n-1), 2(n-1)+1
///   RPDO1 0x200+n (DLC 2): controlword u16, sent only when it changes
///   TPDO1 0x180+n (DLC 8): statusword u16, position i32 counts, velocity i16 in 8 counts/s
#include <array>
#include <cstdint>
#include <span>

#include "mrac/drive/cia301.hpp"
#include "mrac/msg/wire.hpp"

namespace mrac::drive {

enum class Mapping : std::uint8_t { kDefault, kPacked };

/// The most drives one packed RPDO can carry (nodes 1-4).
inline constexpr std::uint8_t kPackedDriveCount = 4;
inline constexpr std::uint32_t kPackedRpdoCobId = kRpdo1Base;  // 0x200: no node uses node id 0
inline constexpr std::int16_t kMaxVoltage_mV = wire::kMaxVoltage_mV;
/// Packed TPDO velocity: one LSB is this many counts/s; saturates at +-32767 LSB.
inline constexpr std::int32_t kPackedVelocityLsb_counts_s = 8;

/// One PDO mapping object of a drive's object dictionary: RPDO1 (0x1600), TPDO1 (0x1A00) or
/// TPDO2 (0x1A01). Sub-index 0 is the entry count; each entry is CiA 301's
/// index << 16 | sub-index << 8 | bit length. Manufacturer objects: 0x2010 target voltage mV,
/// 0x2011 applied voltage mV, 0x2012 packed velocity (kPackedVelocityLsb_counts_s).
struct PdoMappingObject {
  std::uint16_t index = 0;
  std::uint8_t count = 0;
  std::array<std::uint32_t, 4> entries{};
};

/// The mapping objects of `mapping`, as the drives hold them and the gateway audits them.
std::span<const PdoMappingObject> pdo_mapping_objects(Mapping mapping) noexcept;

/// Identity (0x1018) of the simulated drives: vendor id (sub 1) and product code (sub 2).
inline constexpr std::uint32_t kSimVendorId = 0x004D5241;  // "MRA"
inline constexpr std::uint32_t kSimProductCode = 0x00000402;
/// Device type (0x1000) of the simulated drives: CiA 402 (0x0192) servo drive (0x02 << 16).
inline constexpr std::uint32_t kSimDeviceType = 0x00020192;

/// Rounds and clamps a voltage command to the +-5000 mV wire range.
std::int16_t voltage_to_mv(double voltage_v) noexcept;
/// Clamps a wire value to +-5000 mV; `clamped` tells whether it had to.
std::int16_t clamp_voltage_mv(std::int16_t voltage_mv, bool& clamped) noexcept;
/// Rounds to the nearest int16 and saturates (for mA and mV feedback).
std::int16_t saturate_i16(double value) noexcept;
/// Rounds to the nearest int32 and saturates.
std::int32_t saturate_i32(double value) noexcept;
/// counts/s -> packed LSB (round to nearest, saturate), and back.
std::int16_t pack_velocity(std::int32_t velocity_counts_s) noexcept;
std::int32_t unpack_velocity(std::int16_t packed) noexcept;

/// RPDO1 of the default mapping.
struct Rpdo1 {
  std::uint16_t controlword = 0;
  std::int16_t target_voltage_mv = 0;
};

/// TPDO1 of the default mapping.
struct Tpdo1 {
  std::uint16_t statusword = 0;
  std::int32_t position_counts = 0;
  std::int16_t voltage_mv = 0;
};

/// TPDO2 of the default mapping.
struct Tpdo2 {
  std::int32_t velocity_counts_s = 0;
  std::int16_t current_ma = 0;
};

/// TPDO1 of the packed mapping; velocity already unpacked to counts/s.
struct PackedTpdo {
  std::uint16_t statusword = 0;
  std::int32_t position_counts = 0;
  std::int32_t velocity_counts_s = 0;
};

// Default mapping. Decoders check the COB-ID of `node_id` and the exact DLC.

/// Clamps the voltage to +-5000 mV.
CanFrame encode_rpdo1(std::uint8_t node_id, const Rpdo1& rpdo) noexcept;
/// Reports the voltage as received; the drive clamps it.
DecodeStatus decode_rpdo1(const CanFrame& frame, std::uint8_t node_id, Rpdo1& out) noexcept;
CanFrame encode_tpdo1(std::uint8_t node_id, const Tpdo1& tpdo) noexcept;
DecodeStatus decode_tpdo1(const CanFrame& frame, std::uint8_t node_id, Tpdo1& out) noexcept;
CanFrame encode_tpdo2(std::uint8_t node_id, const Tpdo2& tpdo) noexcept;
DecodeStatus decode_tpdo2(const CanFrame& frame, std::uint8_t node_id, Tpdo2& out) noexcept;

// Packed mapping.

/// voltages_mv[n-1] is joint n; each is clamped to +-5000 mV.
CanFrame encode_packed_rpdo(
    const std::array<std::int16_t, kPackedDriveCount>& voltages_mv) noexcept;
/// The slice of node_id (1-4) from the shared RPDO.
DecodeStatus decode_packed_rpdo(const CanFrame& frame, std::uint8_t node_id,
                                std::int16_t& voltage_mv) noexcept;
CanFrame encode_controlword_rpdo(std::uint8_t node_id, std::uint16_t controlword) noexcept;
DecodeStatus decode_controlword_rpdo(const CanFrame& frame, std::uint8_t node_id,
                                     std::uint16_t& controlword) noexcept;
/// Packs the velocity (see kPackedVelocityLsb_counts_s).
CanFrame encode_packed_tpdo(std::uint8_t node_id, const PackedTpdo& tpdo) noexcept;
DecodeStatus decode_packed_tpdo(const CanFrame& frame, std::uint8_t node_id,
                                PackedTpdo& out) noexcept;

}  // namespace mrac::drive
