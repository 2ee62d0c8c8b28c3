#pragma once
/// The safety vocabulary shared by the supervisor, the gateway and the planner
/// (values as on the SafetyState topic, docs/topics.md and docs/safety.md).
#include <cstdint>

#include "mrac/msg/wire.hpp"

namespace mrac::safety {

using wire::SafetyStateId;
using wire::StopCategory;

enum class Reason : std::uint32_t {
  kNone = 0,
  kStopRequested = 1,
  kGatewaySilent = 2,
  kControllerSilent = 3,
  kPlannerSilent = 4,
  kPositionLimit = 5,
  kVelocityLimit = 6,
  kFollowingError = 7,
  kSaturation = 8,
  kNonFinite = 9,
  kDriveFault = 10,
  kBusFault = 11,
  kGatewayStopped = 12,
  kDriveParameter = 13,       ///< a safety-relevant drive parameter read back wrong
  kAnotherMaster = 14,        ///< an RPDO or SDO request on the bus that the gateway did not send
  kDriveRebooted = 15,        ///< a drive's boot-up, heartbeat state or identity changed
  kForeignSafetyWriter = 16,  ///< SafetyState from a writer that is not the supervisor
  kSecondController = 17,     ///< two live controllers for one joint
  kSupervisorRestarted = 18,  ///< the supervisor started while the gateway held a stop
  kDriveLeftOperation = 19,   ///< a drive left Operation enabled while RUNNING
};

const char* to_string(SafetyStateId state) noexcept;
const char* to_string(Reason reason) noexcept;
/// "cat 0", "cat 1", "cat 2" or "none" (IEC 60204-1 stop categories).
const char* to_string(StopCategory category) noexcept;

/// True in states where motion must not continue (a stop is being executed or done).
constexpr bool is_stop_state(SafetyStateId s) noexcept {
  return s == SafetyStateId::kStopping || s == SafetyStateId::kStopped ||
         s == SafetyStateId::kFault;
}

}  // namespace mrac::safety
