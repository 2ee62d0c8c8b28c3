#include "move_client.hpp"

#include <algorithm>
#include <cstdio>
#include <thread>
#include <type_traits>

#include "mrac/common/clock.hpp"
#include "mrac/dds/publisher.hpp"

namespace mrac::move {
namespace {

constexpr const char* kSource = "mrac-move";
constexpr auto kGatewayWait = std::chrono::milliseconds(1000);

template <class T>
Result<void> publish(dds::Participant& participant, const T& sample, std::chrono::milliseconds wait,
                     const char* expected_subscriber) {
  dds::TopicQos qos;
  qos.preset = dds::QosPreset::kCommand;
  auto writer = dds::Publisher<T>::create(participant, qos);
  if (!writer) {
    return std::unexpected(writer.error());
  }
  const std::string topic = dds::TopicTraits<T>::kName;
  const std::string domain = std::to_string(participant.config().domain_id);
  if (!(*writer)->wait_for_matched(1, wait)) {
    return fail("nothing subscribes to " + topic + " on DDS domain " + domain + " (waited " +
                std::to_string(wait.count()) + " ms; is " + expected_subscriber +
                " running on that domain?)");
  }
  // The command is VOLATILE: a reader matched after the write never gets it. The recorder
  // (and monitors) subscribe too and may match first, and an acknowledgment from them alone
  // would report a lost request as delivered (seen under load: a reset that never reached the
  // supervisor). So wait for the expected subscriber's participant by name, then until no
  // further reader matched for kSettle (bounded by `wait`).
  if (!(*writer)->wait_for_reader_of(expected_subscriber, wait)) {
    return fail(std::string(expected_subscriber) + " does not subscribe to " + topic +
                " on DDS domain " + domain + " (waited " + std::to_string(wait.count()) +
                " ms; other readers matched: " + std::to_string((*writer)->matched()) + ")");
  }
  // A reset must reach the gateway too: it lifts its own latched stop only on a reset it
  // received itself (docs/safety.md). Best effort: without a gateway there is nothing to lift.
  if constexpr (std::is_same_v<T, msg::SafetyCommand>) {
    if (sample.command() == 1 &&
        !(*writer)->wait_for_reader_of("mrac-gateway", std::min(wait, kGatewayWait))) {
      std::fprintf(stderr,
                   "mrac-move: no mrac-gateway subscribes to SafetyCommand; sending the "
                   "reset to the supervisor only\n");
    }
  }
  constexpr auto kSettle = std::chrono::milliseconds(300);
  const auto deadline = std::chrono::steady_clock::now() + wait;
  auto quiet_since = std::chrono::steady_clock::now();
  std::int32_t seen = (*writer)->matched();
  while (std::chrono::steady_clock::now() < deadline &&
         std::chrono::steady_clock::now() - quiet_since < kSettle) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if ((*writer)->matched() != seen) {
      seen = (*writer)->matched();
      quiet_since = std::chrono::steady_clock::now();
    }
  }
  if (!(*writer)->write(sample)) {
    return fail("the DDS write on " + topic + " failed");
  }
  if (!(*writer)->wait_for_acknowledgments(wait)) {
    return fail("the " + topic + " subscriber on domain " + domain +
                " did not acknowledge within " + std::to_string(wait.count()) + " ms");
  }
  return {};
}

}  // namespace

const char* topic_of(const Request& request) {
  return std::holds_alternative<StopRequest>(request) ||
                 std::holds_alternative<ResetRequest>(request)
             ? "SafetyCommand"
             : "MotionRequest";
}

std::string describe(const Request& request) {
  if (const auto* stop = std::get_if<StopRequest>(&request)) {
    return "stop category " + std::to_string(stop->category);
  }
  if (std::holds_alternative<ResetRequest>(request)) {
    return "reset";
  }
  if (const auto* goal = std::get_if<GoalRequest>(&request)) {
    std::string text = "point-to-point goal";
    for (const double q : goal->position_rad) {
      text += " " + std::to_string(q);
    }
    return text + " rad, velocity scale " + std::to_string(goal->velocity_scale);
  }
  if (const auto* sine = std::get_if<SineRequest>(&request)) {
    return "sine T=" + std::to_string(sine->period_s) + " s, amplitude " +
           std::to_string(sine->amplitude_rad) + " rad";
  }
  return "hold";
}

msg::SafetyCommand to_safety_command(const Request& request, std::uint64_t request_id,
                                     std::int64_t stamp_ns) {
  msg::SafetyCommand command;
  command.request_id(request_id);
  command.stamp_ns(stamp_ns);
  command.source(kSource);
  if (const auto* stop = std::get_if<StopRequest>(&request)) {
    command.command(0);
    command.stop_category(stop->category);
  } else {
    command.command(1);
    command.stop_category(255);
  }
  return command;
}

msg::MotionRequest to_motion_request(const Request& request, std::uint64_t request_id,
                                     std::int64_t stamp_ns) {
  msg::MotionRequest motion;
  motion.request_id(request_id);
  motion.stamp_ns(stamp_ns);
  motion.kind(0);
  motion.velocity_scale(1.0);
  if (const auto* goal = std::get_if<GoalRequest>(&request)) {
    motion.kind(2);
    motion.goal_position_rad(goal->position_rad);
    motion.velocity_scale(goal->velocity_scale);
  } else if (const auto* sine = std::get_if<SineRequest>(&request)) {
    motion.kind(1);
    motion.sine_period_s(sine->period_s);
    motion.sine_amplitude_rad(
        {sine->amplitude_rad, sine->amplitude_rad, sine->amplitude_rad, sine->amplitude_rad});
    motion.duration_s(sine->duration_s);
  }
  return motion;
}

Result<void> send(dds::Participant& participant, const Request& request,
                  std::chrono::milliseconds wait) {
  const auto request_id = static_cast<std::uint64_t>(realtime_ns());
  const std::int64_t stamp_ns = realtime_ns();
  if (std::string(topic_of(request)) == "SafetyCommand") {
    return publish(participant, to_safety_command(request, request_id, stamp_ns), wait,
                   "mrac-supervisor");
  }
  return publish(participant, to_motion_request(request, request_id, stamp_ns), wait,
                 "mrac-planner");
}

}  // namespace mrac::move
