#include "mrac/drive/cia402.hpp"

namespace mrac::drive {
namespace {

using S = DriveState;
using C = DriveCommand;

struct StatusPattern {
  std::uint16_t mask;
  std::uint16_t value;
  DriveState state;
};

// CiA 402 table 30: the bits 0-3, 5 and 6 that identify each state.
constexpr StatusPattern kStatusPatterns[] = {
    {0x004F, 0x0000, S::kNotReadyToSwitchOn},  {0x004F, 0x0040, S::kSwitchOnDisabled},
    {0x006F, 0x0021, S::kReadyToSwitchOn},     {0x006F, 0x0023, S::kSwitchedOn},
    {0x006F, 0x0027, S::kOperationEnabled},    {0x006F, 0x0007, S::kQuickStopActive},
    {0x004F, 0x000F, S::kFaultReactionActive}, {0x004F, 0x0008, S::kFault},
};

}  // namespace

DriveCommand decode_controlword(std::uint16_t cw, std::uint16_t previous_cw,
                                DriveState state) noexcept {
  if ((cw & controlword::kFaultReset) != 0) {
    const bool rising = (previous_cw & controlword::kFaultReset) == 0;
    return rising ? C::kFaultReset : C::kNone;
  }
  if ((cw & controlword::kEnableVoltage) == 0) {
    return C::kDisableVoltage;
  }
  if ((cw & controlword::kQuickStop) == 0) {
    return C::kQuickStop;
  }
  if ((cw & controlword::kSwitchOn) == 0) {
    return C::kShutdown;
  }
  if ((cw & controlword::kEnableOperation) == 0) {
    return state == S::kOperationEnabled ? C::kDisableOperation : C::kSwitchOn;
  }
  return C::kEnableOperation;
}

std::uint16_t controlword_for(DriveCommand command) noexcept {
  switch (command) {
    case C::kShutdown:
      return 0x0006;
    case C::kSwitchOn:
    case C::kDisableOperation:
      return 0x0007;
    case C::kEnableOperation:
      return 0x000F;
    case C::kQuickStop:
      return 0x0002;
    case C::kFaultReset:
      return 0x0080;
    case C::kDisableVoltage:
    case C::kNone:
      break;
  }
  return 0x0000;
}

std::optional<DriveState> next_state(DriveState state, DriveCommand command,
                                     bool quick_stop_can_resume) noexcept {
  switch (state) {
    case S::kSwitchOnDisabled:
      if (command == C::kShutdown) {
        return S::kReadyToSwitchOn;  // 2
      }
      break;
    case S::kReadyToSwitchOn:
      switch (command) {
        case C::kSwitchOn:
          return S::kSwitchedOn;  // 3
        case C::kEnableOperation:
          return S::kOperationEnabled;  // 3 + 4
        case C::kDisableVoltage:
        case C::kQuickStop:
          return S::kSwitchOnDisabled;  // 7
        default:
          break;
      }
      break;
    case S::kSwitchedOn:
      switch (command) {
        case C::kEnableOperation:
          return S::kOperationEnabled;  // 4
        case C::kShutdown:
          return S::kReadyToSwitchOn;  // 6
        case C::kDisableVoltage:
        case C::kQuickStop:
          return S::kSwitchOnDisabled;  // 10
        default:
          break;
      }
      break;
    case S::kOperationEnabled:
      switch (command) {
        case C::kDisableOperation:
          return S::kSwitchedOn;  // 5
        case C::kShutdown:
          return S::kReadyToSwitchOn;  // 8
        case C::kDisableVoltage:
          return S::kSwitchOnDisabled;  // 9
        case C::kQuickStop:
          return S::kQuickStopActive;  // 11
        default:
          break;
      }
      break;
    case S::kQuickStopActive:
      if (command == C::kDisableVoltage) {
        return S::kSwitchOnDisabled;  // 12
      }
      if (command == C::kEnableOperation && quick_stop_can_resume) {
        return S::kOperationEnabled;  // 16
      }
      break;
    case S::kFault:
      if (command == C::kFaultReset) {
        return S::kSwitchOnDisabled;  // 15
      }
      break;
    case S::kNotReadyToSwitchOn:
    case S::kFaultReactionActive:
      break;  // only automatic transitions leave these
  }
  return std::nullopt;
}

std::uint16_t statusword_for(DriveState state) noexcept {
  using namespace statusword;
  switch (state) {
    case S::kNotReadyToSwitchOn:
      return 0;
    case S::kSwitchOnDisabled:
      return kSwitchOnDisabled;
    case S::kReadyToSwitchOn:
      return kReadyToSwitchOn | kVoltageEnabled | kQuickStop;
    case S::kSwitchedOn:
      return kReadyToSwitchOn | kSwitchedOn | kVoltageEnabled | kQuickStop;
    case S::kOperationEnabled:
      return kReadyToSwitchOn | kSwitchedOn | kOperationEnabled | kVoltageEnabled | kQuickStop;
    case S::kQuickStopActive:
      return kReadyToSwitchOn | kSwitchedOn | kOperationEnabled | kVoltageEnabled;
    case S::kFaultReactionActive:
      return kReadyToSwitchOn | kSwitchedOn | kOperationEnabled | kFault | kVoltageEnabled;
    case S::kFault:
      return kFault;
  }
  return 0;
}

std::optional<DriveState> state_from_statusword(std::uint16_t sw) noexcept {
  for (const StatusPattern& pattern : kStatusPatterns) {
    if ((sw & pattern.mask) == pattern.value) {
      return pattern.state;
    }
  }
  return std::nullopt;
}

const char* to_string(DriveState state) noexcept {
  switch (state) {
    case S::kNotReadyToSwitchOn:
      return "Not ready to switch on";
    case S::kSwitchOnDisabled:
      return "Switch on disabled";
    case S::kReadyToSwitchOn:
      return "Ready to switch on";
    case S::kSwitchedOn:
      return "Switched on";
    case S::kOperationEnabled:
      return "Operation enabled";
    case S::kQuickStopActive:
      return "Quick stop active";
    case S::kFaultReactionActive:
      return "Fault reaction active";
    case S::kFault:
      return "Fault";
  }
  return "?";
}

const char* to_string(DriveCommand command) noexcept {
  switch (command) {
    case C::kNone:
      return "none";
    case C::kShutdown:
      return "shutdown";
    case C::kSwitchOn:
      return "switch on";
    case C::kEnableOperation:
      return "enable operation";
    case C::kDisableVoltage:
      return "disable voltage";
    case C::kQuickStop:
      return "quick stop";
    case C::kDisableOperation:
      return "disable operation";
    case C::kFaultReset:
      return "fault reset";
  }
  return "?";
}

}  // namespace mrac::drive
