#pragma once
/// The CiA 402 (IEC 61800-7-201) drive state machine: states, controlword commands, statusword
/// bits, and the transition table. Pure functions shared by the drive and the master side.
#include <cstdint>
#include <optional>

namespace mrac::drive {

enum class DriveState : std::uint8_t {
  kNotReadyToSwitchOn,
  kSwitchOnDisabled,
  kReadyToSwitchOn,
  kSwitchedOn,
  kOperationEnabled,
  kQuickStopActive,
  kFaultReactionActive,
  kFault,
};
inline constexpr int kDriveStateCount = 8;

enum class DriveCommand : std::uint8_t {
  kNone,  ///< the controlword asks for nothing new
  kShutdown,
  kSwitchOn,
  kEnableOperation,
  kDisableVoltage,
  kQuickStop,
  kDisableOperation,
  kFaultReset,
};
inline constexpr int kDriveCommandCount = 8;

/// Controlword bits (object 0x6040).
namespace controlword {
inline constexpr std::uint16_t kSwitchOn = 1U << 0;
inline constexpr std::uint16_t kEnableVoltage = 1U << 1;
inline constexpr std::uint16_t kQuickStop = 1U << 2;  ///< active low: 0 requests a quick stop
inline constexpr std::uint16_t kEnableOperation = 1U << 3;
inline constexpr std::uint16_t kFaultReset = 1U << 7;  ///< acts on its rising edge
}  // namespace controlword

/// Statusword bits (object 0x6041).
namespace statusword {
inline constexpr std::uint16_t kReadyToSwitchOn = 1U << 0;
inline constexpr std::uint16_t kSwitchedOn = 1U << 1;
inline constexpr std::uint16_t kOperationEnabled = 1U << 2;
inline constexpr std::uint16_t kFault = 1U << 3;
inline constexpr std::uint16_t kVoltageEnabled = 1U << 4;
inline constexpr std::uint16_t kQuickStop = 1U << 5;  ///< active low: 0 while quick stop active
inline constexpr std::uint16_t kSwitchOnDisabled = 1U << 6;
inline constexpr std::uint16_t kWarning = 1U << 7;
inline constexpr std::uint16_t kRemote = 1U << 9;
inline constexpr std::uint16_t kTargetReached = 1U << 10;
inline constexpr std::uint16_t kInternalLimitActive = 1U << 11;
}  // namespace statusword

/// The command a controlword gives in `state`. The standard encodes "switch on" and "disable
/// operation" alike (0bxxxx0111): it is kDisableOperation in Operation enabled. Bit 7 set gives
/// kFaultReset on its rising edge (bit 7 clear in `previous_controlword`) and kNone otherwise.
DriveCommand decode_controlword(std::uint16_t controlword, std::uint16_t previous_controlword,
                                DriveState state) noexcept;

/// The standard controlword of a command (kFaultReset: 0x0080; send 0 before it for an edge).
std::uint16_t controlword_for(DriveCommand command) noexcept;

/// The transition a command triggers (CiA 402 transitions 2-12, 15, 16), or nullopt when the
/// command is not valid in `state` and is ignored. Enable operation in Ready to switch on is
/// transitions 3 + 4. Transition 16 (Quick stop active -> Operation enabled) exists only when
/// the quick stop option code is 5-8 (`quick_stop_can_resume`).
std::optional<DriveState> next_state(DriveState state, DriveCommand command,
                                     bool quick_stop_can_resume) noexcept;

/// The statusword state bits (0-3, 4, 5, 6) of `state`.
std::uint16_t statusword_for(DriveState state) noexcept;

/// The state a statusword shows (standard masks), or nullopt for an impossible bit pattern.
std::optional<DriveState> state_from_statusword(std::uint16_t statusword) noexcept;

const char* to_string(DriveState state) noexcept;
const char* to_string(DriveCommand command) noexcept;

}  // namespace mrac::drive
