#pragma once
/// CiA 301 objects of the predefined connection set: COB-IDs, NMT, SYNC, heartbeat and EMCY.
/// Pure codecs: no I/O, no allocation. Decoders validate the COB-ID, DLC and contents and never
/// trust a malformed frame.
#include <array>
#include <cstdint>

#include "mrac/can/can_frame.hpp"

namespace mrac::drive {

using can::CanFrame;

inline constexpr std::uint8_t kMinNodeId = 1;
inline constexpr std::uint8_t kMaxNodeId = 127;
/// The gateway is the CANopen master and produces its own heartbeat as this node.
inline constexpr std::uint8_t kMasterNodeId = 0x7F;

inline constexpr std::uint32_t kNmtCobId = 0x000;
inline constexpr std::uint32_t kSyncCobId = 0x080;
inline constexpr std::uint32_t kEmcyBase = 0x080;
inline constexpr std::uint32_t kTpdo1Base = 0x180;
inline constexpr std::uint32_t kRpdo1Base = 0x200;
inline constexpr std::uint32_t kTpdo2Base = 0x280;
inline constexpr std::uint32_t kSdoResponseBase = 0x580;  ///< server -> client
inline constexpr std::uint32_t kSdoRequestBase = 0x600;   ///< client -> server
inline constexpr std::uint32_t kHeartbeatBase = 0x700;

constexpr bool is_node_id(unsigned id) { return id >= kMinNodeId && id <= kMaxNodeId; }

/// Outcome of decoding one frame. Anything but kOk means the frame was not used.
enum class DecodeStatus : std::uint8_t {
  kOk,
  kNotClassic,  ///< extended id, RTR, error frame or DLC > 8: never a CANopen object here
  kWrongId,     ///< not the COB-ID this decoder (or this node) consumes
  kWrongDlc,
  kBadContent,  ///< right id and length, but a field value the standard does not allow
};

/// True for a classic 11-bit data frame with DLC <= 8, the only kind CANopen uses here.
constexpr bool is_classic_data(const CanFrame& frame) {
  return !frame.extended && !frame.rtr && !frame.error && can::is_valid(frame);
}

/// The objects of the CiA 301 predefined connection set.
enum class CobType : std::uint8_t {
  kNmt,
  kSync,
  kEmcy,
  kTime,
  kTpdo1,
  kRpdo1,
  kTpdo2,
  kRpdo2,
  kTpdo3,
  kRpdo3,
  kTpdo4,
  kRpdo4,
  kSdoResponse,
  kSdoRequest,
  kHeartbeat,
  kUnknown,
};

struct CobId {
  CobType type = CobType::kUnknown;
  std::uint8_t node_id = 0;  ///< 0 for NMT, SYNC, TIME, and a PDO COB-ID without a node
};

/// Splits an 11-bit COB-ID into function code and node id.
CobId classify(std::uint32_t cob_id) noexcept;

// NMT (0x000: command, node; node 0 addresses all nodes)

enum class NmtCommand : std::uint8_t {
  kStart = 0x01,
  kStop = 0x02,
  kEnterPreOperational = 0x80,
  kResetNode = 0x81,
  kResetCommunication = 0x82,
};

struct NmtMessage {
  NmtCommand command = NmtCommand::kStart;
  std::uint8_t node_id = 0;  ///< 0 = all nodes
};

CanFrame encode_nmt(NmtCommand command, std::uint8_t node_id) noexcept;
DecodeStatus decode_nmt(const CanFrame& frame, NmtMessage& out) noexcept;

// SYNC (0x080, DLC 0)

CanFrame encode_sync() noexcept;
DecodeStatus decode_sync(const CanFrame& frame) noexcept;

// Heartbeat (0x700 + node, DLC 1: NMT state)

/// NMT state as carried by the heartbeat; kBootUp is also the state while initialising.
enum class NmtState : std::uint8_t {
  kBootUp = 0x00,
  kStopped = 0x04,
  kOperational = 0x05,
  kPreOperational = 0x7F,
};

struct Heartbeat {
  std::uint8_t node_id = 0;
  NmtState state = NmtState::kBootUp;
};

CanFrame encode_heartbeat(std::uint8_t node_id, NmtState state) noexcept;
/// Accepts any node 1-127; the caller checks whose heartbeat it is.
DecodeStatus decode_heartbeat(const CanFrame& frame, Heartbeat& out) noexcept;

// EMCY (0x080 + node, DLC 8: error code u16 LE, error register u8, 5 vendor bytes)

/// Emergency error codes (CiA 301 table 21, CiA 402 annex) used by the drives.
namespace emcy {
inline constexpr std::uint16_t kErrorReset = 0x0000;  ///< "no error": sent when a fault clears
inline constexpr std::uint16_t kGeneric = 0x1000;
inline constexpr std::uint16_t kContinuousOverCurrent = 0x2310;
inline constexpr std::uint16_t kCommunication = 0x8100;   ///< NMT stop or reset communication
inline constexpr std::uint16_t kHeartbeatError = 0x8130;  ///< life guard or heartbeat error
inline constexpr std::uint16_t kPdoLength = 0x8210;       ///< PDO not processed: length error
inline constexpr std::uint16_t kPositionLimit = 0x8612;   ///< CiA 402: reference limit
}  // namespace emcy

/// Error register bits (object 0x1001).
namespace error_register {
inline constexpr std::uint8_t kGeneric = 0x01;
inline constexpr std::uint8_t kCurrent = 0x02;
inline constexpr std::uint8_t kVoltage = 0x04;
inline constexpr std::uint8_t kTemperature = 0x08;
inline constexpr std::uint8_t kCommunication = 0x10;
inline constexpr std::uint8_t kDeviceProfile = 0x20;
inline constexpr std::uint8_t kManufacturer = 0x80;
}  // namespace error_register

struct Emcy {
  std::uint8_t node_id = 0;
  std::uint16_t error_code = 0;
  std::uint8_t error_register = 0;
  std::array<std::uint8_t, 5> vendor{};
};

CanFrame encode_emcy(const Emcy& emcy) noexcept;
DecodeStatus decode_emcy(const CanFrame& frame, Emcy& out) noexcept;

}  // namespace mrac::drive
