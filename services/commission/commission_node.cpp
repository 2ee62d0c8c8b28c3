#include "commission_node.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "mrac/common/clock.hpp"
#include "mrac/common/units.hpp"
#include "mrac/dds/joint_filter.hpp"
#include "mrac/msg/wire.hpp"
#include "mrac/service/signals.hpp"

namespace mrac::commission {
namespace {

constexpr auto kOperationEnabled = static_cast<std::uint8_t>(wire::DriveStateId::kOperationEnabled);
constexpr auto kRunning = static_cast<std::uint8_t>(wire::SafetyStateId::kRunning);
/// A live excitation with no complete cycle for this long stops.
constexpr double kSilenceLimit_s = 0.5;
/// ControllerStatus-compatible law id for "none of the four laws": the commissioning.
constexpr std::uint8_t kCommissioningLawId = 255;

}  // namespace

const char* to_string(LiveOutcome outcome) noexcept {
  switch (outcome) {
    case LiveOutcome::kDone:
      return "done";
    case LiveOutcome::kBoundAbort:
      return "aborted: a bound would be crossed";
    case LiveOutcome::kSupervisorStopped:
      return "aborted: the supervisor left RUNNING";
    case LiveOutcome::kStartTimeout:
      return "the supervisor never reached RUNNING with every drive enabled";
    case LiveOutcome::kInterrupted:
      return "interrupted";
  }
  return "unknown";
}

CommissionNode::CommissionNode(std::vector<LiveJoint> joints,
                               std::vector<ident::JointCommissioner> commissioners, double rate_hz,
                               double start_timeout_s)
    : joints_(std::move(joints)),
      commissioners_(std::move(commissioners)),
      period_s_(1.0 / rate_hz),
      start_timeout_s_(start_timeout_s) {
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    command_[i].joint_id(static_cast<std::uint32_t>(joints_[i].joint_id));
    command_[i].law_id(kCommissioningLawId);
  }
}

Result<void> CommissionNode::configure() {
  if (joints_.empty() || joints_.size() > kMaxJoints || commissioners_.size() != joints_.size()) {
    return fail("1 to 4 joints, each with its commissioner, got " + std::to_string(joints_.size()));
  }
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 * period_s_));
  const auto loop = dds::loop_qos(period);
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    dds::Participant& participant = *joints_[i].participant;
    auto loop_in = loop;  // the joint's partition, where the gateway reads its commands
    loop_in.partition = dds::joint_partition(joints_[i].joint_id);
    auto pub = dds::Publisher<msg::JointCommand>::create(participant, loop_in);
    if (!pub) {
      return std::unexpected(pub.error());
    }
    command_pub_[i] = std::move(*pub);
    dds::SubscriberCallbacks<msg::JointState> callbacks;
    callbacks.on_sample = [this, i](const msg::JointState& s, const dds::SampleMeta&) {
      on_state(i, s);
    };
    auto sub = dds::Subscriber<msg::JointState>::create(participant, loop_in, callbacks,
                                                        dds::joint_filter(joints_[i].joint_id));
    if (!sub) {
      return std::unexpected(sub.error());
    }
    state_sub_[i] = std::move(*sub);
  }
  dds::SubscriberCallbacks<msg::SafetyState> on_safety;
  on_safety.on_sample = [this](const msg::SafetyState& s, const dds::SampleMeta&) {
    safety_reason_.store(s.reason_code(), std::memory_order_relaxed);
    safety_state_.store(s.state(), std::memory_order_release);
  };
  dds::TopicQos state_qos;
  state_qos.preset = dds::QosPreset::kState;
  auto safety =
      dds::Subscriber<msg::SafetyState>::create(*joints_[0].participant, state_qos, on_safety);
  if (!safety) {
    return std::unexpected(safety.error());
  }
  safety_sub_ = std::move(*safety);
  return {};
}

void CommissionNode::on_state(std::size_t slot, const msg::JointState& s) noexcept {
  if (s.joint_id() != static_cast<std::uint32_t>(joints_[slot].joint_id) ||
      !std::isfinite(s.position_rad())) {
    return;
  }
  parked_[slot].store({s.seq(), realtime_ns(), s.position_rad(), s.applied_voltage_v(),
                       s.drive_state(), s.flags()});
  wake_.notify();
}

void CommissionNode::publish(std::size_t slot, const Parked& state, double voltage_v) noexcept {
  msg::JointCommand& c = command_[slot];
  c.seq(state.seq);
  c.state_received_ns(state.received_ns);
  c.writer_seq(++writer_seq_[slot]);
  c.voltage_v(voltage_v);
  c.status_bits(0);
  c.stamp_ns(realtime_ns());
  command_pub_[slot]->write(c);
}

void CommissionNode::hold_zero(int cycles) noexcept {
  std::array<std::uint64_t, kMaxJoints> answered{};
  const auto until =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(cycles * period_s_ + 0.05);
  while (std::chrono::steady_clock::now() < until) {
    const std::uint32_t seen = wake_.count();
    for (std::size_t i = 0; i < joints_.size(); ++i) {
      const Parked p = parked_[i].load();
      if (p.seq > answered[i]) {
        publish(i, p, 0.0);
        answered[i] = p.seq;
      }
    }
    wake_.wait_for(seen, 2'000'000);
  }
}

LiveResult CommissionNode::run() {
  LiveResult result;
  std::uint64_t answered = 0;
  std::uint64_t first_seq = 0;
  bool exciting = false;
  const auto start = std::chrono::steady_clock::now();
  auto last_cycle = start;
  std::array<double, kMaxJoints> position_deg{};
  std::array<double, kMaxJoints> voltage_v{};
  while (true) {
    if (service::stop_requested()) {
      hold_zero(5);
      result.outcome = LiveOutcome::kInterrupted;
      result.message = "stopped by a signal";
      return result;
    }
    const std::uint32_t seen = wake_.count();
    // The cycle every commissioned joint has reported.
    std::array<Parked, kMaxJoints> cycle{};
    std::uint64_t seq = ~std::uint64_t{0};
    std::uint64_t newest = 0;
    for (std::size_t i = 0; i < joints_.size(); ++i) {
      cycle[i] = parked_[i].load();
      seq = std::min(seq, cycle[i].seq);
      newest = std::max(newest, cycle[i].seq);
    }
    if (seq == 0 || seq <= answered || seq != newest) {
      if (!exciting &&
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >
              start_timeout_s_) {
        result.outcome = LiveOutcome::kStartTimeout;
        result.message =
            "no RUNNING with every drive enabled within " + std::to_string(start_timeout_s_) + " s";
        return result;
      }
      if (exciting) {
        // No complete cycle: the gateway or a joint's samples stopped. The supervisor will
        // leave RUNNING; do not wait for the next sample to notice.
        const double silent_s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - last_cycle).count();
        if (safety_state_.load(std::memory_order_acquire) != kRunning ||
            silent_s > kSilenceLimit_s) {
          hold_zero(5);
          result.outcome = LiveOutcome::kSupervisorStopped;
          result.message = "no complete cycle for " + std::to_string(silent_s) +
                           " s (safety state " + std::to_string(safety_state_.load()) + ")";
          return result;
        }
      }
      wake_.wait_for(seen, static_cast<std::int64_t>(2e9 * period_s_));
      continue;
    }
    last_cycle = std::chrono::steady_clock::now();
    const bool running = safety_state_.load(std::memory_order_acquire) == kRunning;
    bool enabled = true;
    for (std::size_t i = 0; i < joints_.size(); ++i) {
      enabled = enabled && cycle[i].drive_state == kOperationEnabled &&
                (cycle[i].flags & wire::kFlagAllEnabled) != 0;
    }
    if (!exciting && running && enabled) {
      exciting = true;
      first_seq = seq;
      spdlog::info("supervisor RUNNING, every drive enabled: excitation starts at cycle {}", seq);
    } else if (exciting && !running) {
      hold_zero(5);
      result.outcome = LiveOutcome::kSupervisorStopped;
      result.message =
          "the supervisor left RUNNING (state " + std::to_string(safety_state_.load()) +
          ", reason " + std::to_string(safety_reason_.load()) +
          ") at t = " + std::to_string(static_cast<double>(seq - first_seq) * period_s_) + " s";
      return result;
    }
    if (exciting && answered != 0 && seq > answered + 1) {
      result.skipped_cycles += seq - answered - 1;
    }
    // JointState k reports the voltage applied up to its SYNC: command k−1, or the one the
    // gateway substituted when k−1's came late. The fit must see that input, not ours.
    if (exciting && seq == answered + 1) {
      for (std::size_t i = 0; i < joints_.size(); ++i) {
        if (cycle[i].applied_voltage_v != voltage_v[i]) {
          ++result.substituted_commands;
        }
        commissioners_[i].correct_last_voltage(cycle[i].applied_voltage_v);
      }
    }
    answered = seq;
    ++result.cycles;
    if (!exciting) {
      for (std::size_t i = 0; i < joints_.size(); ++i) {
        publish(i, cycle[i], 0.0);
      }
      continue;
    }
    const double t_s = static_cast<double>(seq - first_seq) * period_s_;
    for (std::size_t i = 0; i < joints_.size(); ++i) {
      position_deg[i] = deg_from_rad(cycle[i].position_rad);
    }
    const std::size_t count = joints_.size();
    const ident::JointsCycle step = ident::step_joints(std::span(commissioners_.data(), count), t_s,
                                                       std::span(position_deg.data(), count),
                                                       std::span(voltage_v.data(), count));
    for (std::size_t i = 0; i < count; ++i) {
      publish(i, cycle[i], voltage_v[i]);  // all 0 V on an abort
    }
    if (step.aborted >= 0) {
      const auto i = static_cast<std::size_t>(step.aborted);
      hold_zero(5);
      result.outcome = LiveOutcome::kBoundAbort;
      result.message = "joint " + std::to_string(joints_[i].joint_id) + ": " +
                       ident::to_string(step.status) + " at t = " + std::to_string(t_s) +
                       " s (position " + std::to_string(position_deg[i]) + " deg)";
      return result;
    }
    bool all_finished = true;
    for (std::size_t i = 0; i < count; ++i) {
      all_finished = all_finished && commissioners_[i].finished(t_s);
    }
    if (all_finished) {
      hold_zero(5);
      result.outcome = LiveOutcome::kDone;
      return result;
    }
  }
}

}  // namespace mrac::commission
