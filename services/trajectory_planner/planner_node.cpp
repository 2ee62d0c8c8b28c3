#include "planner_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <thread>

#include "mrac/common/clock.hpp"
#include "mrac/common/text.hpp"
#include "mrac/common/units.hpp"
#include "mrac/msg/wire.hpp"
#include "mrac/safety/safety_types.hpp"
#include "mrac/service/signals.hpp"

namespace mrac::planner {
namespace {

using planning::kJointCount;
using planning::MotionMode;

constexpr std::uint8_t kAllJoints = (1U << kJointCount) - 1U;
// The configured trajectory starts only with the arm this close to its q(0); farther away
// (a planner restarted mid-run) the planner holds where the arm is.
constexpr double kMaxStartOffsetDeg = 1.0;
constexpr double kMaxStartOffsetRad = rad_from_deg(kMaxStartOffsetDeg);
/// SafetyState is published at >= 20 Hz; docs/topics.md gives readers a 200 ms deadline.
constexpr auto kSafetyStateDeadline = std::chrono::milliseconds(200);

// A stop state, or (once started) no SafetyState within its deadline.
bool is_stop_state(std::uint8_t state, bool started) noexcept {
  if (state == wire::kNoSafetyState) {
    return started;
  }
  return safety::is_stop_state(static_cast<wire::SafetyStateId>(state));
}

const char* safety_state_name(std::uint8_t state) {
  if (state == wire::kNoSafetyState) {
    return "none (no SafetyState within its deadline)";
  }
  return safety::to_string(static_cast<wire::SafetyStateId>(state));
}

const char* request_kind_name(std::uint8_t kind) {
  switch (kind) {
    case 0:
      return "hold";
    case 1:
      return "sine";
    case 2:
      return "point-to-point";
    default:
      return "unknown kind";
  }
}

// A rejection in degrees, ASCII, short enough for MotionResult.reason (string<96>); the log
// has planning::describe()'s full text.
std::string short_rejection(const planning::GoalCheck& check) {
  using planning::Quantity;
  using planning::Rejection;
  const char* what = "rejected";
  switch (check.rejection) {
    case Rejection::kNone:
      return "accepted";
    case Rejection::kNotFinite:
      what = "not a finite value";
      break;
    case Rejection::kOutsideLimits:
      what = "goal outside the joint limits";
      break;
    case Rejection::kVelocityScale:
      what = "velocity scale out of range";
      break;
    case Rejection::kSinePeriod:
      what = "sine period too short";
      break;
    case Rejection::kSineVelocity:
      what = "sine peak velocity above the limit";
      break;
    case Rejection::kSineAcceleration:
      what = "sine peak acceleration above the limit";
      break;
    case Rejection::kSineOutsideLimits:
      what = "sine leaves the joint limits";
      break;
    case Rejection::kBrakeOutsideLimits:
      what = "braking would leave the joint limits";
      break;
    case Rejection::kDuration:
      what = "duration out of range";
      break;
  }
  const bool angular = check.quantity == Quantity::kPosition ||
                       check.quantity == Quantity::kVelocity ||
                       check.quantity == Quantity::kAcceleration;
  const char* unit = check.quantity == Quantity::kPosition       ? " deg"
                     : check.quantity == Quantity::kVelocity     ? " deg/s"
                     : check.quantity == Quantity::kAcceleration ? " deg/s^2"
                     : check.quantity == Quantity::kTime         ? " s"
                                                                 : "";
  const auto value = [&](double v) {
    return std::isfinite(v) ? number_text(angular ? deg_from_rad(v) : v, 4)
                            : std::string(v > 0   ? "inf"
                                          : v < 0 ? "-inf"
                                                  : "nan");
  };
  std::string text = check.joint == 0 ? std::string() : fmt::format("joint {}: ", check.joint);
  text += fmt::format("{}: {}{} (allowed [{}, {}]{})", what, value(check.value), unit,
                      value(check.min), value(check.max), unit);
  return text;
}

}  // namespace

PlannerNode::PlannerNode(const NodeConfig& config)
    : config_(config),
      period_s_(std::chrono::duration<double>(config.period).count()),
      planner_(config.limits, period_s_) {}

Result<std::unique_ptr<PlannerNode>> PlannerNode::create(dds::Participant& participant,
                                                         const NodeConfig& config) {
  std::unique_ptr<PlannerNode> node(new PlannerNode(config));
  PlannerNode* self = node.get();
  // Neither the setpoints nor the planner's JointState reader carry a deadline or lease: no
  // reader acts on them (dds::watch_qos), and each would wake Fast DDS's event thread.
  const dds::TopicQos loop = dds::watch_qos();

  auto setpoint_pubs = dds::joint_publishers<msg::JointSetpoint, kJointCount>(participant, loop);
  if (!setpoint_pubs) {
    return std::unexpected(setpoint_pubs.error());
  }
  self->setpoint_pubs_ = std::move(*setpoint_pubs);

  dds::TopicQos result_qos;
  result_qos.preset = dds::QosPreset::kResult;
  auto result_pub = dds::Publisher<msg::MotionResult>::create(participant, result_qos);
  if (!result_pub) {
    return std::unexpected(result_pub.error());
  }
  self->result_pub_ = std::move(*result_pub);

  dds::SubscriberCallbacks<msg::SafetyState> on_safety;
  on_safety.on_sample = [self](const msg::SafetyState& s, const dds::SampleMeta&) {
    self->on_safety_state(s);
  };
  on_safety.on_deadline_missed = [self] {
    self->safety_deadline_misses_.fetch_add(1, std::memory_order_relaxed);
    self->safety_state_.store(wire::kNoSafetyState);
  };
  dds::TopicQos state_qos;
  state_qos.preset = dds::QosPreset::kState;
  state_qos.deadline = kSafetyStateDeadline;
  auto safety_sub = dds::Subscriber<msg::SafetyState>::create(participant, state_qos, on_safety);
  if (!safety_sub) {
    return std::unexpected(safety_sub.error());
  }
  self->safety_sub_ = std::move(*safety_sub);

  dds::SubscriberCallbacks<msg::MotionRequest> on_request;
  on_request.on_sample = [self](const msg::MotionRequest& r, const dds::SampleMeta&) {
    self->on_motion_request(r);
  };
  dds::TopicQos command_qos;
  command_qos.preset = dds::QosPreset::kCommand;
  auto request_sub =
      dds::Subscriber<msg::MotionRequest>::create(participant, command_qos, on_request);
  if (!request_sub) {
    return std::unexpected(request_sub.error());
  }
  self->request_sub_ = std::move(*request_sub);

  dds::SubscriberCallbacks<msg::JointState> on_state;
  on_state.on_sample = [self](const msg::JointState& s, const dds::SampleMeta&) {
    self->on_joint_state(s);
  };
  auto state_sub = dds::Subscriber<msg::JointState>::create(participant, loop, on_state);
  if (!state_sub) {
    return std::unexpected(state_sub.error());
  }
  self->state_sub_ = std::move(*state_sub);
  return node;
}

void PlannerNode::on_safety_state(const msg::SafetyState& state) noexcept {
  safety_state_.store(state.state(), std::memory_order_release);
}

void PlannerNode::on_motion_request(const msg::MotionRequest& request) noexcept {
  if (!requests_.push(request)) {
    dropped_requests_.fetch_add(1, std::memory_order_relaxed);
  }
}

void PlannerNode::on_joint_state(const msg::JointState& state) noexcept {
  const std::uint32_t joint_id = state.joint_id();
  if (joint_id < 1 || joint_id > kJointCount || !std::isfinite(state.position_rad()) ||
      !std::isfinite(state.velocity_rad_s())) {
    rejected_states_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  const std::size_t i = joint_id - 1;
  const auto bit = static_cast<std::uint8_t>(1U << i);
  const std::uint64_t seq = state.seq();
  const bool again = seq == state_seq_seen_[i];  // the gateway's lock-step re-send
  state_seq_seen_[i] = std::max(state_seq_seen_[i], seq);
  if (last_acted_seq_ && seq <= *last_acted_seq_) {
    if (seq == *last_acted_seq_) {  // a late sample of the cycle acted on: still fresh
      measured_[i] = {state.position_rad(), state.velocity_rad_s()};
      joints_measured_ |= bit;
      if (again) {
        // Its controller has not answered yet, perhaps for want of this cycle's setpoint
        // (matched after it was written, or lost).
        republish(i, seq);
      }
    } else {
      rejected_states_.fetch_add(1, std::memory_order_relaxed);
    }
    return;
  }
  if (cycle_.joints_seen != 0 && seq != cycle_.seq) {
    if (seq < cycle_.seq) {
      rejected_states_.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    incomplete_cycles_.fetch_add(1, std::memory_order_relaxed);
    act(cycle_);  // a sample is missing: act on what arrived before the next cycle starts
    cycle_ = {};
  }
  measured_[i] = {state.position_rad(), state.velocity_rad_s()};
  joints_measured_ |= bit;
  cycle_.seq = seq;
  cycle_.joints_seen |= bit;
  cycle_.all_enabled = cycle_.all_enabled && (state.flags() & wire::kFlagAllEnabled) != 0;
  if (cycle_.joints_seen == kAllJoints) {
    act(cycle_);
    cycle_ = {};
  }
}

void PlannerNode::act(const CycleInput& input) noexcept {
  if (joints_measured_ != kAllJoints) {
    return;  // nothing to hold at yet
  }
  if (!observer_matched_ && !observer_ready()) {
    return;  // not acted on: the gateway's re-sent JointState brings this cycle again
  }
  const std::uint64_t seq = input.seq;
  last_acted_seq_ = seq;
  cycles_.fetch_add(1, std::memory_order_relaxed);
  const std::uint8_t safety = safety_state_.load(std::memory_order_acquire);
  const bool started = seq0_.has_value();

  if (is_stop_state(safety, started)) {
    if (!stopped_) {
      planner_.stop(measured_, seq);
      stopped_ = true;
      abort_active(seq, Event::Cause::kStop, 0);
      report({Event::Kind::kStopping, seq, 0, 0, safety, {}, planner_.segment_duration_s(), 0.0});
    }
  } else if (stopped_ && planner_.sample(seq).mode != MotionMode::kControlledStop) {
    planner_.hold(measured_positions(), seq);
    stopped_ = false;
    report({Event::Kind::kHeldAfterStop, seq, 0, 0, safety, {}, 0.0, 0.0});
  }

  const bool running = static_cast<wire::SafetyStateId>(safety) == wire::SafetyStateId::kRunning;
  if (!started && !stopped_) {
    if (running && input.all_enabled) {
      start_trajectory(seq);
    } else {
      planner_.hold(measured_positions(), seq);
    }
  }
  apply_requests(seq, seq0_ && running && input.all_enabled && !stopped_ && !end_seq_);

  if (seq0_ && config_.duration_s > 0.0) {
    const std::uint64_t end =
        *seq0_ + static_cast<std::uint64_t>(std::llround(config_.duration_s / period_s_));
    if (!end_seq_ && seq + 1 >= end) {
      if (!stopped_) {
        planner_.hold_current(end);
      }
      end_seq_ = end;
      abort_active(seq, Event::Cause::kRunEnded, 0);
      report({Event::Kind::kDurationEnded, end, 0, 0, safety, {}, config_.duration_s, 0.0});
    }
    const auto one_second = static_cast<std::uint64_t>(std::llround(1.0 / period_s_));
    if (end_seq_ && seq >= *end_seq_ + one_second) {
      finished_.store(true, std::memory_order_release);
    }
  }
  if (active_ && active_->end_seq && seq >= *active_->end_seq) {
    Event done{Event::Kind::kDone, seq, active_->request_id, active_->kind, safety, {}, 0.0, 0.0};
    report(done);
    active_.reset();
  }
  publish(seq);
}

bool PlannerNode::observer_ready() noexcept {
  bool matched = true;
  for (const auto& pub : setpoint_pubs_) {
    matched = matched && (config_.observer.empty() || pub->has_reader_of(config_.observer));
  }
  const std::int64_t now = monotonic_ns();
  if (observer_wait_from_ns_ == 0) {
    observer_wait_from_ns_ = now;
  }
  if (!matched &&
      now - observer_wait_from_ns_ > static_cast<std::int64_t>(config_.observer_timeout_s * 1e9)) {
    observer_timed_out_.store(true, std::memory_order_relaxed);
    matched = true;  // plan without it
  }
  observer_matched_ = matched;
  return matched;
}

void PlannerNode::abort_active(std::uint64_t seq, Event::Cause cause,
                               std::uint64_t superseded_by) noexcept {
  if (!active_) {
    return;
  }
  Event aborted{Event::Kind::kAborted,
                seq,
                active_->request_id,
                active_->kind,
                safety_state_.load(std::memory_order_relaxed),
                {},
                0.0,
                0.0};
  aborted.cause = cause;
  aborted.superseded_by = superseded_by;
  report(aborted);
  active_.reset();
}

void PlannerNode::start_trajectory(std::uint64_t seq) noexcept {
  seq0_ = seq;
  double start_error_rad = 0.0;
  Event::Kind kind = Event::Kind::kStarted;
  if (config_.start.sine) {
    const planning::PlannedCycle held = planner_.sample(seq);
    // Validated at start-up; t = (seq − seq₀)·period from here on.
    (void)planner_.start_sine(config_.start.sine_joints, 0.0, seq);
    const planning::PlannedCycle at_zero = planner_.sample(seq);
    for (std::size_t i = 0; i < kJointCount; ++i) {
      start_error_rad = std::max(
          start_error_rad, std::abs(measured_[i].position_rad - at_zero.joints[i].position_rad));
    }
    if (start_error_rad > kMaxStartOffsetRad) {
      // E.g. a planner restarted mid-run: the sine would step the setpoint to q(0).
      planning::JointArray position_rad{};
      for (std::size_t i = 0; i < kJointCount; ++i) {
        position_rad[i] = held.joints[i].position_rad;
      }
      planner_.hold(position_rad, seq);
      kind = Event::Kind::kHeldAwayFromStart;
    }
  } else {
    planner_.hold(measured_positions(), seq);
  }
  report({kind,
          seq,
          0,
          0,
          static_cast<std::uint8_t>(wire::SafetyStateId::kRunning),
          {},
          0.0,
          start_error_rad});
}

void PlannerNode::apply_requests(std::uint64_t seq, bool accepting) noexcept {
  msg::MotionRequest r;
  while (requests_.pop(r)) {
    Event event{Event::Kind::kAccepted,
                seq,
                r.request_id(),
                r.kind(),
                safety_state_.load(std::memory_order_relaxed),
                {},
                0.0,
                0.0};
    if (!accepting) {
      event.kind = Event::Kind::kNotRunning;
      rejected_requests_.fetch_add(1, std::memory_order_relaxed);
      report(event);
      continue;
    }
    switch (r.kind()) {
      case 0:
        planner_.brake_and_hold(seq);
        break;
      case 1: {
        planning::JointArray amplitude_rad{};
        planning::JointArray phase_rad{};
        for (std::size_t i = 0; i < kJointCount; ++i) {
          amplitude_rad[i] = r.sine_amplitude_rad()[i];
          phase_rad[i] = r.sine_phase_rad()[i];
        }
        event.check = planner_.start_sine_from_current(amplitude_rad, phase_rad, r.sine_period_s(),
                                                       r.duration_s(), seq);
        break;
      }
      case 2: {
        planning::JointArray goal_rad{};
        for (std::size_t i = 0; i < kJointCount; ++i) {
          goal_rad[i] = r.goal_position_rad()[i];
        }
        // 0 is the IDL default: the full configured limits.
        const double scale = r.velocity_scale() == 0.0 ? 1.0 : r.velocity_scale();
        event.check = planner_.start_move(goal_rad, scale, seq);
        break;
      }
      default:
        event.kind = Event::Kind::kUnknownKind;
        rejected_requests_.fetch_add(1, std::memory_order_relaxed);
        report(event);
        continue;
    }
    if (!event.check.ok()) {
      event.kind = Event::Kind::kRejected;
      rejected_requests_.fetch_add(1, std::memory_order_relaxed);
    } else {
      event.duration_s = planner_.segment_duration_s();
      abort_active(seq, Event::Cause::kSuperseded, r.request_id());
      ActiveRequest active{r.request_id(), r.kind(), std::nullopt};
      if (std::isfinite(event.duration_s)) {
        active.end_seq = seq + static_cast<std::uint64_t>(std::ceil(event.duration_s / period_s_));
      }
      active_ = active;
    }
    report(event);
  }
}

void PlannerNode::publish(std::uint64_t seq) noexcept {
  for (const std::uint64_t s : {seq, seq + 1}) {
    if (last_published_seq_ && s <= *last_published_seq_) {
      continue;
    }
    const planning::PlannedCycle cycle = planner_.sample(s);
    const bool time_running = seq0_ && s >= *seq0_;
    for (std::size_t i = 0; i < kJointCount; ++i) {
      setpoint_msg_.joint_id(static_cast<std::uint32_t>(i + 1));
      setpoint_msg_.seq(s);
      setpoint_msg_.stamp_ns(realtime_ns());
      setpoint_msg_.writer_seq(++writer_seq_[i]);
      setpoint_msg_.position_rad(cycle.joints[i].position_rad);
      setpoint_msg_.velocity_rad_s(cycle.joints[i].velocity_rad_s);
      setpoint_msg_.acceleration_rad_s2(cycle.joints[i].acceleration_rad_s2);
      setpoint_msg_.mode(static_cast<std::uint8_t>(cycle.mode));
      setpoint_msg_.flags(time_running ? wire::kSetpointFlagTimeRunning : std::uint16_t{0});
      setpoint_pubs_[i]->write(setpoint_msg_);
      written_[i][s % 2] = setpoint_msg_;
    }
    last_published_seq_ = s;
  }
}

void PlannerNode::republish(std::size_t i, std::uint64_t seq) noexcept {
  for (const std::uint64_t s : {seq, seq + 1}) {
    msg::JointSetpoint& again = written_[i][s % 2];
    if (again.seq() != s) {
      continue;  // not written (yet)
    }
    again.stamp_ns(realtime_ns());  // the controllers check the stamp's age
    setpoint_pubs_[i]->write(again);
    republished_.fetch_add(1, std::memory_order_relaxed);
  }
}

planning::JointArray PlannerNode::measured_positions() const noexcept {
  planning::JointArray out{};
  for (std::size_t i = 0; i < kJointCount; ++i) {
    out[i] = measured_[i].position_rad;
  }
  return out;
}

void PlannerNode::report(const Event& event) noexcept {
  if (!events_.push(event)) {
    dropped_events_.fetch_add(1, std::memory_order_relaxed);
  }
}

void PlannerNode::log(const Event& e) const {
  switch (e.kind) {
    case Event::Kind::kStarted:
      spdlog::info(
          "seq0 = {}: every drive enabled and the supervisor RUNNING; trajectory time starts "
          "({}); largest |measured - q(0)| = {:.3f} deg",
          e.seq, config_.start.sine ? "sine, eq. (19)" : "hold", deg_from_rad(e.start_error_rad));
      break;
    case Event::Kind::kHeldAwayFromStart:
      spdlog::warn(
          "seq0 = {}: every drive enabled and the supervisor RUNNING, but the arm is {:.2f} deg "
          "from the trajectory's start q(0) (more than {} deg): holding where it is instead of "
          "stepping there; a MotionRequest (mrac-move) moves it from here",
          e.seq, deg_from_rad(e.start_error_rad), kMaxStartOffsetDeg);
      break;
    case Event::Kind::kStopping:
      spdlog::warn(
          "seq {}: safety state {}: controlled stop of every joint from its measured state "
          "({:.3f} s), then hold",
          e.seq, safety_state_name(e.safety_state), e.duration_s);
      break;
    case Event::Kind::kHeldAfterStop:
      spdlog::info("seq {}: safety state {}: holding where the arm is until a new MotionRequest",
                   e.seq, safety_state_name(e.safety_state));
      break;
    case Event::Kind::kAccepted:
      spdlog::info("MotionRequest {} ({}) accepted at seq {}: planned motion {:.3f} s",
                   e.request_id, request_kind_name(e.request_kind), e.seq, e.duration_s);
      break;
    case Event::Kind::kRejected:
      spdlog::warn("MotionRequest {} ({}) rejected: {}", e.request_id,
                   request_kind_name(e.request_kind), planning::describe(e.check));
      break;
    case Event::Kind::kUnknownKind:
      spdlog::warn("MotionRequest {} rejected: unknown kind {} (0 hold, 1 sine, 2 point-to-point)",
                   e.request_id, e.request_kind);
      break;
    case Event::Kind::kNotRunning:
      spdlog::warn(
          "MotionRequest {} ({}) rejected: the planner is not running (supervisor state {}; "
          "it needs RUNNING with every drive enabled, no stop and the run not ended)",
          e.request_id, request_kind_name(e.request_kind), safety_state_name(e.safety_state));
      break;
    case Event::Kind::kDurationEnded:
      spdlog::info("seq {}: --duration {} s reached: holding the final setpoint, exiting in 1 s",
                   e.seq, e.duration_s);
      break;
    case Event::Kind::kDone:
      spdlog::info("MotionRequest {} ({}) done at seq {}", e.request_id,
                   request_kind_name(e.request_kind), e.seq);
      break;
    case Event::Kind::kAborted:
      spdlog::warn("MotionRequest {} ({}) aborted at seq {}: {}", e.request_id,
                   request_kind_name(e.request_kind), e.seq, result_reason(e));
      break;
  }
}

std::string PlannerNode::result_reason(const Event& e) const {
  switch (e.kind) {
    case Event::Kind::kAccepted:
      return std::isfinite(e.duration_s) ? fmt::format("planned motion {:.3f} s", e.duration_s)
                                         : std::string("runs until the next request");
    case Event::Kind::kRejected:
      return short_rejection(e.check);
    case Event::Kind::kUnknownKind:
      return fmt::format("unknown kind {} (0 hold, 1 sine, 2 point-to-point)", e.request_kind);
    case Event::Kind::kNotRunning:
      return fmt::format("the planner is not running (supervisor state {}; it needs RUNNING)",
                         safety_state_name(e.safety_state));
    case Event::Kind::kDone:
      return "reached";
    case Event::Kind::kAborted:
      switch (e.cause) {
        case Event::Cause::kStop:
          return fmt::format("safety state {}: controlled stop", safety_state_name(e.safety_state));
        case Event::Cause::kSuperseded:
          return fmt::format("superseded by MotionRequest {}", e.superseded_by);
        case Event::Cause::kRunEnded:
          return "the run ended (--duration)";
        case Event::Cause::kNone:
          break;
      }
      return "aborted";
    default:
      return {};
  }
}

bool PlannerNode::publish_result(const Event& e) {
  using wire::MotionResultStatus;
  MotionResultStatus status = MotionResultStatus::kAccepted;
  switch (e.kind) {
    case Event::Kind::kAccepted:
      status = MotionResultStatus::kAccepted;
      break;
    case Event::Kind::kRejected:
    case Event::Kind::kUnknownKind:
    case Event::Kind::kNotRunning:
      status = MotionResultStatus::kRejected;
      break;
    case Event::Kind::kDone:
      status = MotionResultStatus::kDone;
      break;
    case Event::Kind::kAborted:
      status = MotionResultStatus::kAborted;
      break;
    default:
      return false;
  }
  msg::MotionResult result;
  result.request_id(e.request_id);
  result.stamp_ns(realtime_ns());
  result.status(static_cast<std::uint8_t>(status));
  result.request_kind(e.request_kind);
  result.duration_s(e.kind == Event::Kind::kAccepted ? e.duration_s : 0.0);
  result.reason(result_reason(e).substr(0, 95));
  return result_pub_->write(result);
}

void PlannerNode::announce_end(const char* why) {
  msg::MotionResult result;
  result.request_id(0);
  result.stamp_ns(realtime_ns());
  result.status(static_cast<std::uint8_t>(wire::MotionResultStatus::kRunEnded));
  result.reason(why);
  result_pub_->write(result);
  // The supervisor tells this end from a death by it: give it time to arrive.
  result_pub_->wait_for_acknowledgments(std::chrono::milliseconds(500));
}

int PlannerNode::run() {
  spdlog::info(
      "planning at {:.1f} Hz; waiting for JointState, SafetyState RUNNING and every "
      "drive enabled",
      1.0 / period_s_);
  Event event;
  bool observer_warned = false;
  while (!service::stop_requested() && !finished_.load(std::memory_order_acquire)) {
    if (!observer_warned && observer_timed_out_.load(std::memory_order_relaxed)) {
      spdlog::warn("{}'s JointSetpoint readers not matched after {} s; planning anyway",
                   config_.observer, config_.observer_timeout_s);
      observer_warned = true;
    }
    while (events_.pop(event)) {
      log(event);
      publish_result(event);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  while (events_.pop(event)) {
    log(event);
    publish_result(event);
  }
  announce_end(finished_.load() ? "run finished (--duration)" : "stopped by signal");
  dds::PublisherStats setpoints;
  for (const auto& pub : setpoint_pubs_) {
    setpoints.written += pub->stats().written;
    setpoints.write_errors += pub->stats().write_errors;
  }
  spdlog::info(
      "{}: {} cycles, {} setpoints written ({} write errors, {} of them re-sent), {} rejected "
      "JointState samples, {} incomplete cycles, {} rejected and {} dropped MotionRequests, {} "
      "SafetyState deadline misses",
      finished_.load() ? "run finished" : "stopped by signal", cycles_.load(), setpoints.written,
      setpoints.write_errors, republished_.load(), rejected_states_.load(),
      incomplete_cycles_.load(), rejected_requests_.load(), dropped_requests_.load(),
      safety_deadline_misses_.load());
  if (dropped_events_.load() > 0) {
    spdlog::warn("{} log events were dropped", dropped_events_.load());
  }
  return 0;
}

}  // namespace mrac::planner
