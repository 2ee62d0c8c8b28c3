#include "joint_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "mrac/common/clock.hpp"
#include "mrac/common/units.hpp"
#include "mrac/config/warm_start.hpp"
#include "mrac/msg/wire.hpp"
#include "mrac/service/signals.hpp"
#include "state_file.hpp"

namespace mrac::joint {
namespace {

constexpr auto kOperationEnabled = static_cast<std::uint8_t>(wire::DriveStateId::kOperationEnabled);

double round_to_millivolt(double voltage_v) noexcept {
  return std::round(voltage_v * 1000.0) / 1000.0;
}

void store_max(std::atomic<std::int64_t>& target, std::int64_t value) noexcept {
  std::int64_t current = target.load(std::memory_order_relaxed);
  while (value > current &&
         !target.compare_exchange_weak(current, value, std::memory_order_relaxed)) {
  }
}

}  // namespace

JointNode::JointNode(dds::Participant& participant, const JointNodeConfig& config,
                     control::JointLaw law)
    : participant_(participant),
      config_(config),
      law_(std::move(law)),
      period_s_(1.0 / config.rate_hz),
      period_ns_(static_cast<std::int64_t>(1e9 / config.rate_hz)),
      status_every_(std::max<std::uint64_t>(
          1, static_cast<std::uint64_t>(std::llround(config.rate_hz / config.status_rate_hz)))),
      checks_({.joint_id = config.joint_id,
               .min_position_rad = config.min_position_rad,
               .max_position_rad = config.max_position_rad,
               .max_setpoint_velocity_rad_s = config.max_setpoint_velocity_rad_s,
               .max_sample_age_ns = static_cast<std::int64_t>(config.max_sample_age_s * 1e9),
               .setpoint_window = config.lockstep ? SequenceWindow::kMaxWindow : 1}) {
  command_.joint_id(static_cast<std::uint32_t>(config.joint_id));
  command_.law_id(static_cast<std::uint8_t>(law_.id()));
  status_.joint_id(static_cast<std::uint32_t>(config.joint_id));
  status_.law_id(static_cast<std::uint8_t>(law_.id()));
}

Result<void> JointNode::configure() {
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 * period_s_));
  // In the joint's partition, where the gateway reads joint N (docs/security.md).
  auto command_qos = dds::joint_command_qos(period, config_.ownership_strength);
  command_qos.partition = dds::joint_partition(config_.joint_id);
  auto command_pub = dds::Publisher<msg::JointCommand>::create(participant_, command_qos);
  if (!command_pub) {
    return std::unexpected(command_pub.error());
  }
  command_pub_ = std::move(*command_pub);
  auto status_pub = dds::Publisher<msg::ControllerStatus>::create(
      participant_, {dds::QosPreset::kStatus, {}, {}, {}});
  if (!status_pub) {
    return std::unexpected(status_pub.error());
  }
  status_pub_ = std::move(*status_pub);

  // Only this joint's samples: the readers are in the joint's partition ("joint2"), so Fast
  // DDS does not even send this process the other joints' JointState and JointSetpoint. Should
  // a writer put another joint in the partition, the joint filter (libs/dds/joint_filter.hpp)
  // drops it on arrival, and passes any joint_id outside 1-4 so that it is rejected and
  // counted here. The callbacks still drop other joints first thing.
  const auto mine = dds::joint_filter(config_.joint_id);
  auto loop_in = dds::joint_state_reader_qos(period);
  loop_in.partition = dds::joint_partition(config_.joint_id);
  dds::SubscriberCallbacks<msg::JointState> on_state;
  on_state.on_sample = [this](const msg::JointState& s, const dds::SampleMeta& m) {
    this->on_state(s, m);
  };
  auto state_sub = dds::Subscriber<msg::JointState>::create(participant_, loop_in, on_state, mine);
  if (!state_sub) {
    return std::unexpected(state_sub.error());
  }
  state_sub_ = std::move(*state_sub);
  // The setpoint reader has no deadline or lease (dds::watch_qos): a missing setpoint is held
  // and flagged per cycle, and the planner's writers offer none.
  auto setpoint_in = dds::watch_qos();
  setpoint_in.partition = loop_in.partition;
  dds::SubscriberCallbacks<msg::JointSetpoint> on_setpoint;
  on_setpoint.on_sample = [this](const msg::JointSetpoint& s, const dds::SampleMeta& m) {
    this->on_setpoint(s, m);
  };
  auto setpoint_sub =
      dds::Subscriber<msg::JointSetpoint>::create(participant_, setpoint_in, on_setpoint, mine);
  if (!setpoint_sub) {
    return std::unexpected(setpoint_sub.error());
  }
  setpoint_sub_ = std::move(*setpoint_sub);
  return {};
}

void JointNode::reject_state(Verdict verdict) noexcept {
  rejected_states_.fetch_add(1, std::memory_order_relaxed);
  last_state_verdict_.store(static_cast<std::uint8_t>(verdict), std::memory_order_relaxed);
  input_flags_.fetch_or(wire::kBitStateRejected, std::memory_order_relaxed);
}

void JointNode::reject_setpoint(Verdict verdict) noexcept {
  rejected_setpoints_.fetch_add(1, std::memory_order_relaxed);
  last_setpoint_verdict_.store(static_cast<std::uint8_t>(verdict), std::memory_order_relaxed);
  input_flags_.fetch_or(wire::kBitSetpointRejected, std::memory_order_relaxed);
}

void JointNode::on_state(const msg::JointState& s, const dds::SampleMeta& meta) noexcept {
  const std::int64_t received = realtime_ns();
  const Verdict verdict = checks_.check_state(
      {s.joint_id(), s.seq(), s.stamp_ns(), s.position_rad(), s.velocity_rad_s()}, meta.writer_id,
      received);
  if (verdict == Verdict::kOtherJoint) {
    return;  // another joint's instance
  }
  if (verdict == Verdict::kDuplicate && config_.lockstep) {
    // The gateway re-sends JointState k while a command of cycle k is missing: if it is ours
    // (lost), the same command again lets the cycle go on. The law does not step again.
    const ParkedState held = parked_.load();
    if (held.valid && held.seq == s.seq() && held.position_rad == s.position_rad() &&
        held.velocity_rad_s == s.velocity_rad_s()) {
      resent_states_.fetch_add(1, std::memory_order_relaxed);
      resend_seq_.store(s.seq(), std::memory_order_release);
      try_answer();
      return;
    }
  }
  if (verdict != Verdict::kAccept) {
    return reject_state(verdict);
  }
  ParkedState parked;
  parked.seq = s.seq();
  parked.received_ns = received;
  parked.position_rad = s.position_rad();
  parked.velocity_rad_s = s.velocity_rad_s();
  parked.applied_voltage_v = s.applied_voltage_v();
  parked.drive_state = s.drive_state();
  parked.flags = s.flags();
  parked.valid = true;
  parked_.store(parked);
  try_answer();
}

void JointNode::on_setpoint(const msg::JointSetpoint& s, const dds::SampleMeta& meta) noexcept {
  const Verdict verdict =
      checks_.check_setpoint({s.joint_id(), s.seq(), s.stamp_ns(), s.position_rad(),
                              s.velocity_rad_s(), s.acceleration_rad_s2()},
                             meta.writer_id, realtime_ns());
  if (verdict == Verdict::kOtherJoint) {
    return;  // another joint's instance
  }
  const SetpointSlot slot{s.seq(), s.position_rad(), s.velocity_rad_s(), s.acceleration_rad_s2(),
                          true};
  if (verdict == Verdict::kDuplicate && config_.lockstep) {
    // The planner re-publishes a cycle's setpoints when the gateway re-sends its JointState
    // (lock-step): the same values again are nothing new; other values under a seq are.
    const SetpointSlot held = ring_[s.seq() % kRing].load();
    if (held.valid && held.seq == slot.seq && held.position_rad == slot.position_rad &&
        held.velocity_rad_s == slot.velocity_rad_s &&
        held.acceleration_rad_s2 == slot.acceleration_rad_s2) {
      resent_setpoints_.fetch_add(1, std::memory_order_relaxed);
      return;
    }
  }
  if (verdict != Verdict::kAccept) {
    return reject_setpoint(verdict);
  }
  ring_[s.seq() % kRing].store(slot);
  if (s.seq() > latest_setpoint_seq_.load(std::memory_order_relaxed)) {
    latest_setpoint_seq_.store(s.seq(), std::memory_order_release);
  }
  try_answer();
}

void JointNode::try_answer() noexcept {
  // One thread at a time runs the law; a caller that finds it busy leaves a note instead of
  // waiting, and the owner runs once more.
  if (busy_.exchange(true, std::memory_order_acquire)) {
    pending_.store(true, std::memory_order_release);
    return;
  }
  while (true) {
    pending_.store(false, std::memory_order_relaxed);
    answer_parked();
    busy_.store(false, std::memory_order_release);
    if (!pending_.load(std::memory_order_acquire) ||
        busy_.exchange(true, std::memory_order_acquire)) {
      return;
    }
  }
}

bool JointNode::observer_ready(std::int64_t now_ns) noexcept {
  if (!config_.lockstep || config_.lockstep_observer.empty() ||
      command_pub_->has_reader_of(config_.lockstep_observer)) {
    observer_matched_ = true;
    return true;
  }
  if (observer_wait_from_ns_ == 0) {
    observer_wait_from_ns_ = now_ns;
  }
  if (now_ns - observer_wait_from_ns_ >
      static_cast<std::int64_t>(config_.observer_timeout_s * 1e9)) {
    observer_timed_out_.store(true, std::memory_order_relaxed);
    observer_matched_ = true;  // cycle without it
    return true;
  }
  return false;
}

bool JointNode::find_setpoint(std::uint64_t seq, SetpointSlot& out) const noexcept {
  const SetpointSlot exact = ring_[seq % kRing].load();
  if (exact.valid && exact.seq == seq) {
    out = exact;
    return true;
  }
  // The newest setpoint at or before `seq` (the planner may also be ahead).
  for (std::uint64_t back = 1; back < kRing && back <= seq; ++back) {
    const SetpointSlot s = ring_[(seq - back) % kRing].load();
    if (s.valid && s.seq == seq - back) {
      out = s;
      return false;
    }
  }
  out.valid = false;
  return false;
}

void JointNode::answer_parked() noexcept {
  const ParkedState st = parked_.load();
  const std::uint64_t again = resend_seq_.exchange(0, std::memory_order_acquire);
  if (again != 0 && again == answered_seq_ && command_.seq() == again) {
    command_.stamp_ns(realtime_ns());  // the same command (seq, voltage, writer_seq) again
    command_pub_->write(command_);
    resent_commands_.fetch_add(1, std::memory_order_relaxed);
  }
  if (!st.valid || st.seq <= answered_seq_) {
    return;
  }
  if (!observer_matched_ && !observer_ready(realtime_ns())) {
    return;  // the gateway re-sends this JointState; it is answered once the observer matched
  }
  SetpointSlot sp;
  const bool exact = find_setpoint(st.seq, sp);
  if (!exact && config_.lockstep) {
    return;  // wait for the setpoint of this very cycle
  }
  std::uint16_t bits = input_flags_.exchange(0, std::memory_order_relaxed);
  if (!exact) {
    missing_setpoints_.fetch_add(1, std::memory_order_relaxed);
    bits |= wire::kBitSetpointHeld;
    if (sp.valid) {
      last_setpoint_ = sp;
    } else if (!last_setpoint_.valid) {
      // Nothing from the planner yet: hold where the joint is.
      last_setpoint_ = {st.seq, st.position_rad, 0.0, 0.0, true};
    }
  } else {
    last_setpoint_ = sp;
  }

  const bool own_enabled = st.drive_state == kOperationEnabled;
  // Not in lock-step: there a gap in wall-clock time is a slow cycle, not another controller
  // driving the joint, and shadowing would leave the cycle without its command for good.
  if (!config_.lockstep && active_ && own_enabled && last_received_ns_ != 0 &&
      st.received_ns - last_received_ns_ > kResyncGapPeriods * period_ns_) {
    // No JointState for a while (a partition) and the drive still enabled: another controller
    // (the standby) drove the joint meanwhile. Keep the learned gains, restart the fast state
    // from this measurement, and shadow for at least kResyncShadow_s before writing again
    // (measured across hosts: writing at once stepped u by 0.24 V).
    if (const auto adapted = law_.adapted_state()) {
      law_.restore(*adapted);
    }
    active_cycles_ = 0;
    resyncs_.fetch_add(1, std::memory_order_relaxed);
    shadow_cycles_ = std::max(
        config_.sync_cycles, static_cast<std::uint64_t>(std::llround(kResyncShadow_s / period_s_)));
  }
  last_received_ns_ = st.received_ns;
  if (!active_ && own_enabled && (st.flags & wire::kFlagAllEnabled) != 0) {
    active_ = true;
    active_cycles_ = 0;
    shadow_cycles_ = config_.sync_cycles;
    law_.reset();  // gains start from their configured initial values or the warm start
    if (config_.warm_start) {
      law_.restore(*config_.warm_start);
    }
  } else if (active_ && !own_enabled) {
    active_ = false;
  }

  double voltage_v = 0.0;
  if (active_) {
    const control::MeasurementDeg meas{deg_from_rad(st.position_rad),
                                       deg_from_rad(st.velocity_rad_s)};
    const control::SetpointDeg target{deg_from_rad(last_setpoint_.position_rad),
                                      deg_from_rad(last_setpoint_.velocity_rad_s),
                                      deg_from_rad(last_setpoint_.acceleration_rad_s2)};
    if (active_cycles_ > 0 && active_cycles_ <= shadow_cycles_) {
      // The last cycle was silent: the drive applied another controller's command, which
      // JointState k reports (the gateway sends command k−1 before SYNC k, and the drive
      // reports the voltage it applied up to that SYNC). The law's observer takes that one
      // instead of its own, so that its d̂ converges to the joint's before the takeover.
      law_.use_applied_voltage(st.applied_voltage_v);
    }
    const std::int64_t t0 = monotonic_ns();
    const control::LawOutput out = law_.step(meas, target, period_s_);
    const std::int64_t step_ns = monotonic_ns() - t0;
    step_time_ns_.store(step_ns, std::memory_order_relaxed);
    store_max(step_time_max_ns_, step_ns);
    voltage_v = round_to_millivolt(out.voltage_v);
    if (out.saturated) {
      bits |= wire::kBitSaturated;
    }
    if (const auto adapted = law_.adapted_state()) {
      adapted_.store({*adapted, true});
    }
    ++active_cycles_;
  }
  if (active_ && active_cycles_ <= shadow_cycles_) {
    answered_seq_ = st.seq;  // shadowing before a takeover: the writer stays silent (not alive)
    return;
  }

  command_.seq(st.seq);
  command_.state_received_ns(st.received_ns);
  command_.writer_seq(++writer_seq_);
  command_.voltage_v(voltage_v);
  if (config_.ownership_strength < dds::kPrimaryStrength) {
    bits |= wire::kBitStandby;
  }
  command_.status_bits(bits);
  command_.stamp_ns(realtime_ns());
  command_pub_->write(command_);
  commands_sent_.fetch_add(1, std::memory_order_relaxed);
  answered_seq_ = st.seq;
  store_max(path_time_max_ns_, command_.stamp_ns() - st.received_ns);
  if (writer_seq_ % status_every_ == 0) {
    publish_status(st, last_setpoint_);
  }
}

void JointNode::publish_status(const ParkedState& st, const SetpointSlot& sp) noexcept {
  const control::LawDiagnostics d = law_.diagnostics();
  const auto state_stats = state_sub_->stats();
  status_.seq(st.seq);
  status_.stamp_ns(realtime_ns());
  status_.writer_seq(++status_writer_seq_);
  status_.status_bits(command_.status_bits());
  status_.k1(d.k1);
  status_.k2(d.k2);
  status_.phi(d.phi);
  status_.disturbance_estimate_v(d.disturbance_estimate);
  status_.reference_position_rad(rad_from_deg(d.reference_position_deg));
  status_.reference_velocity_rad_s(rad_from_deg(d.reference_velocity_deg_s));
  status_.setpoint_position_rad(sp.position_rad);
  status_.tracking_error_rad(st.position_rad - sp.position_rad);
  status_.voltage_v(command_.voltage_v());
  status_.step_time_ns(step_time_ns_.load(std::memory_order_relaxed));
  status_.step_time_max_ns(step_time_max_ns_.load(std::memory_order_relaxed));
  status_.sample_path_time_max_ns(path_time_max_ns_.load(std::memory_order_relaxed));
  status_.commands_sent(commands_sent_.load(std::memory_order_relaxed));
  status_.rejected_states(rejected_states_.load(std::memory_order_relaxed));
  status_.rejected_setpoints(rejected_setpoints_.load(std::memory_order_relaxed));
  status_.missing_setpoints(missing_setpoints_.load(std::memory_order_relaxed));
  status_.deadline_missed_raw(state_stats.deadline_missed_raw);
  status_.deadline_missed_events(state_stats.deadline_missed_events);
  status_pub_->write(status_);
}

JointNodeCounters JointNode::counters() const noexcept {
  return {commands_sent_.load(),
          rejected_states_.load(),
          rejected_setpoints_.load(),
          missing_setpoints_.load(),
          step_time_max_ns_.load(),
          path_time_max_ns_.load(),
          state_saves_,
          state_save_max_ns_,
          resent_setpoints_.load(),
          resent_states_.load(),
          resent_commands_.load()};
}

void JointNode::save_state() {
  const AdaptedSnapshot snapshot = adapted_.load();
  if (config_.state_file.empty() || !snapshot.valid) {
    return;
  }
  const std::int64_t t0 = monotonic_ns();
  const config::WarmStartRecord record{.joint_id = config_.joint_id,
                                       .law = law_.id(),
                                       .saved_ns = realtime_ns(),
                                       .state = snapshot.state};
  if (auto ok = write_file_atomically(config_.state_file, config::format_warm_start(record)); !ok) {
    spdlog::warn("{}", ok.error().message);
    return;
  }
  ++state_saves_;
  state_save_max_ns_ = std::max(state_save_max_ns_, monotonic_ns() - t0);
}

int JointNode::run() {
  std::uint64_t reported_states = 0;
  std::uint64_t reported_setpoints = 0;
  const auto save_every = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(config_.save_every_s));
  auto next_save = std::chrono::steady_clock::now() + save_every;
  bool observer_warned = false;
  while (!service::stop_requested()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (!observer_warned && observer_timed_out_.load(std::memory_order_relaxed)) {
      spdlog::warn("{}'s JointCommand reader not matched after {} s; answering anyway",
                   config_.lockstep_observer, config_.observer_timeout_s);
      observer_warned = true;
    }
    // Saved here, on the main thread: the sample path only stores a snapshot (a seqlock).
    if (config_.save_every_s > 0.0 && std::chrono::steady_clock::now() >= next_save) {
      save_state();
      next_save += save_every;
    }
    const auto c = counters();
    if (c.rejected_states != reported_states) {
      spdlog::warn("rejected {} JointState samples so far (last: {})", c.rejected_states,
                   to_string(static_cast<Verdict>(last_state_verdict_.load())));
      reported_states = c.rejected_states;
    }
    if (c.rejected_setpoints != reported_setpoints) {
      spdlog::warn("rejected {} JointSetpoint samples so far (last: {})", c.rejected_setpoints,
                   to_string(static_cast<Verdict>(last_setpoint_verdict_.load())));
      reported_setpoints = c.rejected_setpoints;
    }
  }
  save_state();  // a clean shutdown
  const auto c = counters();
  spdlog::info(
      "joint {}: {} commands ({} sent again for {} re-sent states), {} states and {} setpoints "
      "rejected, {} held setpoints, {} re-sent setpoints ignored, step max {} ns, sample path "
      "max {} us, {} state saves (max {} us), {} resyncs after a JointState gap",
      config_.joint_id, c.commands_sent, c.resent_commands, c.resent_states, c.rejected_states,
      c.rejected_setpoints, c.missing_setpoints, c.resent_setpoints, c.step_time_max_ns,
      c.sample_path_max_ns / 1000, c.state_saves, c.state_save_max_ns / 1000, resyncs_.load());
  return 0;
}

}  // namespace mrac::joint
