#pragma once
/// The wire vocabulary: the numbers that the topics of idl/ carry (docs/topics.md), in one
/// place. Plain constants, no Fast DDS: the pure libraries use them too.
#include <cstdint>

namespace mrac::wire {

/// Joints of the arm = drives on the bus (CANopen node ids 1..kJointCount). A compile-time
/// constant: the IDL arrays (GatewayStatus.drives, MotionRequest goals) have this size.
inline constexpr int kJointCount = 4;

/// The drive command range: JointCommand.voltage_v within +-kMaxVoltage_v.
inline constexpr double kMaxVoltage_v = 5.0;
/// The same range on the CAN wire, in mV.
inline constexpr std::int16_t kMaxVoltage_mV = 5000;
/// A command within this of the range (a clamped value printed and parsed back) is still in it.
inline constexpr double kVoltageTolerance_v = 0.0005;

/// JointState.drive_state: the CiA 402 state (the order of libs/drive DriveState), or kUnknown
/// when the gateway has no valid state for the drive (never seen, lost on the bus).
enum class DriveStateId : std::uint8_t {
  kNotReadyToSwitchOn = 0,
  kSwitchOnDisabled = 1,
  kReadyToSwitchOn = 2,
  kSwitchedOn = 3,
  kOperationEnabled = 4,
  kQuickStopActive = 5,
  kFaultReactionActive = 6,
  kFault = 7,
  kUnknown = 255,
};

/// JointState.flags bits.
inline constexpr std::uint8_t kFlagHeld = 1U << 0;        ///< a TPDO missed: the value is held
inline constexpr std::uint8_t kFlagAllEnabled = 1U << 1;  ///< every drive is Operation enabled
/// The gateway stopped this drive: its controller missed more than the allowed commands.
inline constexpr std::uint8_t kFlagControllerLost = 1U << 2;

/// JointSetpoint.flags bits: trajectory time is running (t >= 0).
inline constexpr std::uint16_t kSetpointFlagTimeRunning = 1U << 0;

/// JointCommand.status_bits / ControllerStatus.status_bits (docs/topics.md; bit 2, adaptation
/// frozen, is reserved).
/// The command was clamped to +-kMaxVoltage_v.
inline constexpr std::uint16_t kBitSaturated = 1U << 0;
/// No setpoint for this cycle: the last one was used.
inline constexpr std::uint16_t kBitSetpointHeld = 1U << 1;
/// The last JointState was rejected (non-finite, wrong joint, stale stamp, duplicate or
/// backwards seq).
inline constexpr std::uint16_t kBitStateRejected = 1U << 3;
/// The last JointSetpoint was rejected.
inline constexpr std::uint16_t kBitSetpointRejected = 1U << 4;
/// The writer is a joint's standby controller (mrac-joint-N-backup).
inline constexpr std::uint16_t kBitStandby = 1U << 5;

/// SafetyState.state.
enum class SafetyStateId : std::uint8_t {
  kInit = 0,
  kReady = 1,
  kRunning = 2,
  kStopping = 3,
  kStopped = 4,
  kFault = 5,
};
/// A reader's SafetyState.state while it has none: none received yet, or its deadline missed.
/// Never on the wire and not a SafetyStateId, so switches over SafetyStateId stay exhaustive.
inline constexpr std::uint8_t kNoSafetyState = 255;

/// SafetyState.stop_category (IEC 60204-1); kNone while no stop is active.
enum class StopCategory : std::uint8_t { kCat0 = 0, kCat1 = 1, kCat2 = 2, kNone = 255 };

/// GatewayStatus.drives[].nmt_state while the gateway has no heartbeat of the drive.
inline constexpr std::uint8_t kNmtStateUnknown = 255;

/// SafetyCommand.command.
inline constexpr std::uint8_t kCommandStop = 0;
inline constexpr std::uint8_t kCommandReset = 1;

/// MotionResult.status.
enum class MotionResultStatus : std::uint8_t {
  kAccepted = 0,
  kRejected = 1,
  kDone = 2,
  kAborted = 3,
  kRunEnded = 4,  ///< the planner ends its run and exits (request_id 0): not a death
};

}  // namespace mrac::wire
