#include "mrac/safety/safety_types.hpp"

namespace mrac::safety {

const char* to_string(StopCategory category) noexcept {
  switch (category) {
    case StopCategory::kCat0:
      return "cat 0";
    case StopCategory::kCat1:
      return "cat 1";
    case StopCategory::kCat2:
      return "cat 2";
    case StopCategory::kNone:
      return "none";
  }
  return "unknown";
}

const char* to_string(SafetyStateId state) noexcept {
  switch (state) {
    case SafetyStateId::kInit:
      return "INIT";
    case SafetyStateId::kReady:
      return "READY";
    case SafetyStateId::kRunning:
      return "RUNNING";
    case SafetyStateId::kStopping:
      return "STOPPING";
    case SafetyStateId::kStopped:
      return "STOPPED";
    case SafetyStateId::kFault:
      return "FAULT";
  }
  return "UNKNOWN";
}

const char* to_string(Reason reason) noexcept {
  switch (reason) {
    case Reason::kNone:
      return "none";
    case Reason::kStopRequested:
      return "stop requested";
    case Reason::kGatewaySilent:
      return "gateway silent";
    case Reason::kControllerSilent:
      return "controller silent";
    case Reason::kPlannerSilent:
      return "planner silent";
    case Reason::kPositionLimit:
      return "position limit";
    case Reason::kVelocityLimit:
      return "velocity limit";
    case Reason::kFollowingError:
      return "following error";
    case Reason::kSaturation:
      return "command saturated too long";
    case Reason::kNonFinite:
      return "non-finite value";
    case Reason::kDriveFault:
      return "drive fault";
    case Reason::kBusFault:
      return "bus fault";
    case Reason::kGatewayStopped:
      return "gateway stopped the arm";
    case Reason::kDriveParameter:
      return "drive parameter changed";
    case Reason::kAnotherMaster:
      return "another master on the bus";
    case Reason::kDriveRebooted:
      return "drive rebooted or replaced";
    case Reason::kForeignSafetyWriter:
      return "SafetyState from a writer that is not the supervisor";
    case Reason::kSecondController:
      return "a second controller for the joint";
    case Reason::kSupervisorRestarted:
      return "supervisor restarted";
    case Reason::kDriveLeftOperation:
      return "drive left Operation enabled";
  }
  return "unknown";
}

}  // namespace mrac::safety
