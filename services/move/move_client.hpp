#pragma once
// The mrac-move node: one request (a SafetyCommand or a MotionRequest), written once to a
// RELIABLE writer after a subscriber matched, then held until it is acknowledged.
#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <variant>

#include "mrac/common/error.hpp"
#include "mrac/dds/participant.hpp"
#include "mrac/dds/topics.hpp"
#include "mrac/msg/wire.hpp"

namespace mrac::move {

/// What the operator asked for, already checked; angles in SI units.
struct StopRequest {
  std::uint8_t category = 1;  ///< IEC 60204-1 stop category 0, 1 or 2
};
struct ResetRequest {};
struct GoalRequest {
  std::array<double, 4> position_rad{};
  double velocity_scale = 1.0;  ///< (0, 1] of the configured limits
};
struct SineRequest {
  double period_s = 20.0;
  double amplitude_rad = 0.0;
  double duration_s = 0.0;  ///< 0: until the next request
};
struct HoldRequest {};
using Request = std::variant<StopRequest, ResetRequest, GoalRequest, SineRequest, HoldRequest>;

/// The topic a request goes to: "SafetyCommand" or "MotionRequest".
const char* topic_of(const Request& request);
/// One line for the operator, e.g. "stop category 1".
std::string describe(const Request& request);

msg::SafetyCommand to_safety_command(const Request& request, std::uint64_t request_id,
                                     std::int64_t stamp_ns);
msg::MotionRequest to_motion_request(const Request& request, std::uint64_t request_id,
                                     std::int64_t stamp_ns);

/// What became of a request: for a MotionRequest the planner's MotionResult (rejected, done,
/// aborted; accepted when it runs until the next request), for a SafetyCommand kDone once it
/// was acknowledged.
struct MotionOutcome {
  wire::MotionResultStatus status = wire::MotionResultStatus::kDone;
  std::string reason;
  double duration_s = 0.0;  ///< accepted: the planned motion time
};

/// Publishes `request` on `participant`: waits up to `wait` for a subscriber to match and
/// then for its acknowledgment. A MotionRequest with `wait_for_result` then waits up to `wait`
/// for the planner to accept or reject it and, once accepted, up to the planned motion time
/// plus `wait` for done or aborted (`on_accepted` is called in between). Errors say what did
/// not happen and on which domain.
Result<MotionOutcome> send(dds::Participant& participant, const Request& request,
                           std::chrono::milliseconds wait, bool wait_for_result,
                           const std::function<void(const MotionOutcome&)>& on_accepted);

/// "accepted", "rejected", "done", "aborted", "run ended".
const char* status_name(wire::MotionResultStatus status);

}  // namespace mrac::move
