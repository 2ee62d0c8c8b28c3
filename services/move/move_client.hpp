#pragma once
// The mrac-move node: one request (a SafetyCommand or a MotionRequest), written once to a
// RELIABLE writer after a subscriber matched, then held until it is acknowledged.
#include <array>
#include <chrono>
#include <cstdint>
#include <string>
#include <variant>

#include "mrac/common/error.hpp"
#include "mrac/dds/participant.hpp"
#include "mrac/dds/topics.hpp"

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

/// Publishes `request` on `participant`: waits up to `wait` for a subscriber to match and
/// then for its acknowledgment. Errors say what did not happen and on which domain.
Result<void> send(dds::Participant& participant, const Request& request,
                  std::chrono::milliseconds wait);

}  // namespace mrac::move
