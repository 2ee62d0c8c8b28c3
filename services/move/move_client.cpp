#include "move_client.hpp"

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <optional>
#include <thread>
#include <type_traits>

#include "mrac/common/clock.hpp"
#include "mrac/common/units.hpp"
#include "mrac/dds/publisher.hpp"
#include "mrac/dds/subscriber.hpp"
#include "mrac/msg/wire.hpp"

namespace mrac::move {
namespace {

constexpr const char* kSource = "mrac-move";
constexpr auto kGatewayWait = std::chrono::milliseconds(1000);
constexpr auto kLinger = std::chrono::milliseconds(300);
constexpr auto kRecorderSettle = std::chrono::milliseconds(700);
constexpr auto kLateRecorderWait = std::chrono::milliseconds(1500);
/// mrac-record reads MotionRequest and SafetyCommand twice (services/recorder/recorder.cpp): a
/// VOLATILE reader and a TRANSIENT_LOCAL one. Only the second gets a request written before it
/// matched, so a request is recorded only once both matched: "a reader of mrac-record" let the
/// VOLATILE one alone pass for both.
constexpr std::size_t kRecorderReaders = 2;

template <class T>
Result<void> publish(dds::Participant& participant, const T& sample, std::chrono::milliseconds wait,
                     const char* expected_subscriber) {
  // TRANSIENT_LOCAL (kRequest): a recorder whose reader matches after the write still gets the
  // request from this writer; the services read VOLATILE, so they never get it replayed.
  dds::TopicQos qos;
  qos.preset = dds::QosPreset::kRequest;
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
  // The recorder must record every request: wait for its reader too when one runs, and for
  // MotionRequest give its side of the match time as well. A recorder this process has not
  // discovered yet is waited for after the write (below).
  bool recorder_reading = false;
  if (participant.watch_name("mrac-record").alive() > 0) {
    recorder_reading = (*writer)->wait_for_readers_of("mrac-record", kRecorderReaders,
                                                      std::min(wait, kGatewayWait));
    if (!recorder_reading) {
      std::fprintf(stderr, "mrac-move: the running mrac-record does not subscribe to %s yet\n",
                   topic.c_str());
    }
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
  if constexpr (std::is_same_v<T, msg::MotionRequest>) {
    if (recorder_reading) {
      std::this_thread::sleep_for(kRecorderSettle);
    }
  }
  if (!(*writer)->write(sample)) {
    return fail("the DDS write on " + topic + " failed");
  }
  if (!(*writer)->wait_for_acknowledgments(wait)) {
    return fail("the " + topic + " subscriber on domain " + domain +
                " did not acknowledge within " + std::to_string(wait.count()) + " ms");
  }
  // A recorder discovered only now (seen under load: about 1 in 25 requests) matches this
  // writer after the write and gets the request from its history, if the writer is still
  // there: wait for its reader and its acknowledgment, up to kLateRecorderWait.
  // As before the write, the recorder's side of the match needs its time too: an
  // acknowledgment wait right after a late match returned at once (in 28 us, measured: Fast DDS
  // counted the reader that had just matched as acknowledged) and the process left before the
  // recorder's reader had matched this writer: both requests MoveResult.* found unrecorded (in
  // 4 runs, load ~10) had taken this path (planner's result 0.31 s after the stamp).
  if (!recorder_reading) {
    const bool matched = (*writer)->wait_for_readers_of("mrac-record", kRecorderReaders,
                                                        std::min(wait, kLateRecorderWait));
    if (matched) {
      std::this_thread::sleep_for(kRecorderSettle);
    }
    if (matched && !(*writer)->wait_for_acknowledgments(wait)) {
      std::fprintf(stderr, "mrac-move: the mrac-record that joined late did not acknowledge %s\n",
                   topic.c_str());
    } else if (!matched && (*writer)->has_reader_of("mrac-record")) {
      std::fprintf(stderr,
                   "mrac-move: only one of mrac-record's %s readers matched: the %s may "
                   "not be recorded\n",
                   topic.c_str(), topic.c_str());
    }
  }
  // An acknowledged sample may still wait in a reader's history for its listener, and Fast DDS
  // drops the unread samples of a writer whose participant left: exiting at once lost
  // requests in the recorder (2 of 6 in one run). Stay a little.
  std::this_thread::sleep_for(kLinger);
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
    const char* separator = " ";
    for (const double q : goal->position_rad) {
      char deg[32];
      std::snprintf(deg, sizeof deg, "%s%g", separator, deg_from_rad(q));
      text += deg;
      separator = ", ";
    }
    char scale[48];
    std::snprintf(scale, sizeof scale, " deg, velocity scale %g", goal->velocity_scale);
    return text + scale;
  }
  if (const auto* sine = std::get_if<SineRequest>(&request)) {
    char text[96];
    std::snprintf(text, sizeof text, "sine T=%g s, amplitude %g deg", sine->period_s,
                  deg_from_rad(sine->amplitude_rad));
    return text;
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
    command.stop_category(static_cast<std::uint8_t>(wire::StopCategory::kNone));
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

Result<MotionOutcome> send(dds::Participant& participant, const Request& request,
                           std::chrono::milliseconds wait, bool wait_for_result,
                           const std::function<void(const MotionOutcome&)>& on_accepted) {
  const auto request_id = static_cast<std::uint64_t>(realtime_ns());
  const std::int64_t stamp_ns = realtime_ns();
  if (std::string(topic_of(request)) == "SafetyCommand") {
    if (auto sent = publish(participant, to_safety_command(request, request_id, stamp_ns), wait,
                            "mrac-supervisor");
        !sent) {
      return std::unexpected(sent.error());
    }
    return MotionOutcome{wire::MotionResultStatus::kDone, "acknowledged", 0.0};
  }
  // The result reader exists before the request is written: no result can be missed.
  std::mutex mutex;
  std::condition_variable changed;
  std::optional<MotionOutcome> accepted;
  std::optional<MotionOutcome> final_result;
  std::unique_ptr<dds::Subscriber<msg::MotionResult>> results;
  if (wait_for_result) {
    dds::SubscriberCallbacks<msg::MotionResult> callbacks;
    callbacks.on_sample = [&](const msg::MotionResult& r, const dds::SampleMeta&) {
      if (r.request_id() != request_id) {
        return;  // another request's (replayed to this late joiner), or the run's end
      }
      const MotionOutcome outcome{static_cast<wire::MotionResultStatus>(r.status()),
                                  r.reason().c_str(), r.duration_s()};
      std::lock_guard lock(mutex);
      if (outcome.status == wire::MotionResultStatus::kAccepted) {
        accepted = outcome;
      } else {
        final_result = outcome;
      }
      changed.notify_all();
    };
    dds::TopicQos qos;
    qos.preset = dds::QosPreset::kResult;
    auto made = dds::Subscriber<msg::MotionResult>::create(participant, qos, callbacks);
    if (!made) {
      return std::unexpected(made.error());
    }
    results = std::move(*made);
  }
  if (auto sent = publish(participant, to_motion_request(request, request_id, stamp_ns), wait,
                          "mrac-planner");
      !sent) {
    return std::unexpected(sent.error());
  }
  if (!wait_for_result) {
    return MotionOutcome{wire::MotionResultStatus::kAccepted, "acknowledged (not waited for)", 0.0};
  }
  const std::string domain = std::to_string(participant.config().domain_id);
  std::unique_lock lock(mutex);
  if (!changed.wait_for(lock, wait, [&] { return accepted || final_result; })) {
    return fail("no MotionResult from mrac-planner on DDS domain " + domain + " within " +
                std::to_string(wait.count()) + " ms (it acknowledged the request)");
  }
  if (!final_result && !std::isfinite(accepted->duration_s)) {
    return *accepted;  // runs until the next request: nothing more will come
  }
  // The acceptance is reported even when the end came with it: publish() may stay past a short
  // motion (waiting for a late recorder), and "accepted" then went unreported (MoveResult.*).
  if (accepted && on_accepted) {
    const MotionOutcome now_accepted = *accepted;
    lock.unlock();
    on_accepted(now_accepted);
    lock.lock();
  }
  if (!final_result) {
    const MotionOutcome now_accepted = *accepted;
    const auto motion = std::chrono::milliseconds(
        static_cast<std::int64_t>(std::ceil(std::max(0.0, now_accepted.duration_s) * 1000.0)));
    if (!changed.wait_for(lock, motion + wait, [&] { return final_result.has_value(); })) {
      lock.unlock();
      results.reset();
      return fail("accepted, but no done or aborted from mrac-planner within " +
                  std::to_string((motion + wait).count()) + " ms");
    }
  }
  const MotionOutcome outcome = *final_result;
  lock.unlock();
  results.reset();  // no callback may run into this frame's state after return
  return outcome;
}

const char* status_name(wire::MotionResultStatus status) {
  switch (status) {
    case wire::MotionResultStatus::kAccepted:
      return "accepted";
    case wire::MotionResultStatus::kRejected:
      return "rejected";
    case wire::MotionResultStatus::kDone:
      return "done";
    case wire::MotionResultStatus::kAborted:
      return "aborted";
    case wire::MotionResultStatus::kRunEnded:
      return "run ended";
  }
  return "unknown";
}

}  // namespace mrac::move
