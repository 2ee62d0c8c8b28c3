#include "supervisor_node.hpp"

#include <spdlog/spdlog.h>

#include <chrono>

#include "mrac/common/clock.hpp"
#include "mrac/msg/wire.hpp"
#include "mrac/rt/periodic_clock.hpp"
#include "mrac/service/dds_setup.hpp"
#include "mrac/service/signals.hpp"

namespace mrac::supervisor {

using safety::SafetyStateId;
using safety::StopCategory;

namespace {
/// A planner silence this soon after its announced end is that end.
constexpr std::int64_t kPlannerEndGrace_ns = 5'000'000'000;
}  // namespace

dds::TopicQos safety_state_qos(double publish_rate_hz) {
  dds::TopicQos qos;
  qos.preset = dds::QosPreset::kState;
  qos.deadline = std::chrono::nanoseconds(static_cast<std::int64_t>(5e9 / publish_rate_hz));
  return qos;
}

SupervisorNode::SupervisorNode(dds::Participant& participant, const NodeConfig& config)
    : participant_(participant), config_(config), supervisor_(config.safety) {}

Result<void> SupervisorNode::configure() {
  const auto period =
      std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / config_.control_rate_hz));
  auto pub = dds::Publisher<msg::SafetyState>::create(participant_,
                                                      safety_state_qos(config_.publish_rate_hz));
  if (!pub) {
    return std::unexpected(pub.error());
  }
  safety_pub_ = std::move(*pub);

  gateway_peers_ = &participant_.watch_name("mrac-gateway");
  planner_peers_ = &participant_.watch_name("mrac-planner");
  for (int j = 1; j <= safety::kJointCount; ++j) {
    controller_peers_[static_cast<std::size_t>(j - 1)] =
        &participant_.watch_name(service::joint_process_name(j));
    if (config_.standby[static_cast<std::size_t>(j - 1)]) {
      backup_peers_[static_cast<std::size_t>(j - 1)] =
          &participant_.watch_name(service::joint_backup_process_name(j));
    }
  }

  dds::SubscriberCallbacks<msg::JointState> on_state;
  on_state.on_sample = [this](const msg::JointState& s, const dds::SampleMeta& meta) {
    std::lock_guard lock(mutex_);
    if (!gateway_peers_->contains(meta.writer_participant)) {
      ++foreign_samples_;
      return;
    }
    const int j = static_cast<int>(s.joint_id());
    if (j >= 1 && j <= safety::kJointCount) {
      auto& last = last_state_seq_[static_cast<std::size_t>(j - 1)];
      if (s.seq() <= last && last != 0) {
        ++backwards_state_seq_;
      }
      last = s.seq();
    }
    supervisor_.on_joint_state(
        {j, s.seq(), s.position_rad(), s.velocity_rad_s(), s.applied_voltage_v(), s.drive_state(),
         (s.flags() & wire::kFlagAllEnabled) != 0, (s.flags() & wire::kFlagControllerLost) != 0},
        monotonic_ns());
  };
  dds::SubscriberCallbacks<msg::JointSetpoint> on_setpoint;
  on_setpoint.on_sample = [this](const msg::JointSetpoint& s, const dds::SampleMeta& meta) {
    std::lock_guard lock(mutex_);
    if (!planner_peers_->contains(meta.writer_participant)) {
      ++foreign_samples_;
      return;
    }
    supervisor_.on_setpoint(static_cast<int>(s.joint_id()), s.position_rad(), s.velocity_rad_s(),
                            s.acceleration_rad_s2(), monotonic_ns(), s.seq());
  };
  dds::SubscriberCallbacks<msg::JointCommand> on_command;
  on_command.on_sample = [this](const msg::JointCommand& c, const dds::SampleMeta& meta) {
    std::lock_guard lock(mutex_);
    const auto j = c.joint_id();
    const auto from_controller = [&] {
      const dds::NamedPeers* backup = backup_peers_[j - 1];
      return controller_peers_[j - 1]->contains(meta.writer_participant) ||
             (backup != nullptr && backup->contains(meta.writer_participant));
    };
    if (j < 1 || j > safety::kJointCount || !from_controller()) {
      ++foreign_samples_;
      return;
    }
    supervisor_.on_command(static_cast<int>(c.joint_id()), c.voltage_v(),
                           (c.status_bits() & wire::kBitSaturated) != 0, monotonic_ns(), c.seq());
  };
  dds::SubscriberCallbacks<msg::GatewayStatus> on_gateway;
  on_gateway.on_sample = [this](const msg::GatewayStatus& g, const dds::SampleMeta& meta) {
    std::lock_guard lock(mutex_);
    if (!gateway_peers_->contains(meta.writer_participant)) {
      ++foreign_samples_;
      return;
    }
    watch_gateway(g, monotonic_ns());
  };
  dds::SubscriberCallbacks<msg::SafetyCommand> on_safety_command;
  on_safety_command.on_sample = [this](const msg::SafetyCommand& c, const dds::SampleMeta&) {
    std::lock_guard lock(mutex_);
    const auto now = monotonic_ns();
    if (c.command() == wire::kCommandStop) {
      const auto cat = c.stop_category() <= 2 ? static_cast<StopCategory>(c.stop_category())
                                              : StopCategory::kCat1;
      spdlog::warn("stop (category {}) requested by '{}'", static_cast<int>(cat), c.source());
      supervisor_.request_stop(cat, now);
    } else if (c.command() == wire::kCommandReset) {
      spdlog::info("reset requested by '{}'", c.source());
      supervisor_.request_reset(now);
    } else {
      spdlog::warn("ignoring SafetyCommand with unknown command {}", c.command());
    }
  };

  dds::SubscriberCallbacks<msg::MotionResult> on_result;
  on_result.on_sample = [this](const msg::MotionResult& r, const dds::SampleMeta& meta) {
    if (r.status() != static_cast<std::uint8_t>(wire::MotionResultStatus::kRunEnded)) {
      return;
    }
    std::lock_guard lock(mutex_);
    if (!planner_peers_->contains(meta.writer_participant)) {
      ++foreign_samples_;
      return;
    }
    planner_end_ns_ = monotonic_ns();
    spdlog::info(
        "the planner announced the end of its run ({}); its silence from now on is "
        "that end, not a death (the arm still stops)",
        r.reason().c_str());
  };

  // Watching readers: the supervisor's own silence timeout acts, not a DDS deadline
  // (dds::watch_qos); JointCommand keeps its lease for the hand-over to a standby.
  auto s1 = dds::Subscriber<msg::JointState>::create(participant_, dds::watch_qos(), on_state);
  auto s2 = dds::Subscriber<msg::JointSetpoint>::create(participant_, dds::watch_qos(), on_setpoint);
  auto s3 = dds::Subscriber<msg::JointCommand>::create(
      participant_, dds::joint_command_watch_qos(period), on_command);
  auto s4 = dds::Subscriber<msg::GatewayStatus>::create(
      participant_, {dds::QosPreset::kStatus, {}, {}, {}}, on_gateway);
  auto s5 = dds::Subscriber<msg::SafetyCommand>::create(
      participant_, {dds::QosPreset::kCommand, {}, {}, {}}, on_safety_command);
  auto s6 = dds::Subscriber<msg::MotionResult>::create(
      participant_, {dds::QosPreset::kResult, {}, {}, {}}, on_result);
  for (const Error* e :
       {s1 ? nullptr : &s1.error(), s2 ? nullptr : &s2.error(), s3 ? nullptr : &s3.error(),
        s4 ? nullptr : &s4.error(), s5 ? nullptr : &s5.error(), s6 ? nullptr : &s6.error()}) {
    if (e != nullptr) {
      return std::unexpected(*e);
    }
  }
  state_sub_ = std::move(*s1);
  setpoint_sub_ = std::move(*s2);
  command_sub_ = std::move(*s3);
  gateway_sub_ = std::move(*s4);
  command_in_sub_ = std::move(*s5);
  result_sub_ = std::move(*s6);
  return {};
}

void SupervisorNode::watch_gateway(const msg::GatewayStatus& status, std::int64_t now_ns) {
  for (std::size_t i = 0; i < safety::kJointCount; ++i) {
    const std::uint16_t code = status.drives()[i].last_emcy_code();
    if (code != 0 && code != last_emcy_[i]) {
      supervisor_.on_drive_fault(static_cast<int>(i + 1), code, now_ns);
    }
    last_emcy_[i] = code;
  }
  supervisor_.on_gateway_latch(
      {status.latched() != 0, static_cast<safety::Reason>(status.fault_reason()),
       static_cast<int>(status.fault_joint())},
      now_ns);
}

void SupervisorNode::publish(std::int64_t now_realtime_ns) {
  const auto& v = supervisor_.verdict();
  msg::SafetyState out;
  out.counter(++counter_);
  out.stamp_ns(now_realtime_ns);
  out.state(static_cast<std::uint8_t>(v.state));
  out.stop_category(static_cast<std::uint8_t>(v.category));
  out.offending_joint(static_cast<std::uint8_t>(v.offending_joint));
  out.reason_code(static_cast<std::uint32_t>(v.reason));
  out.reason_text(v.text.substr(0, 96));
  safety_pub_->write(out);
}

int SupervisorNode::run() {
  const auto period_ns = static_cast<std::int64_t>(1e9 / config_.rate_hz);
  const auto publish_every_ns = static_cast<std::int64_t>(1e9 / config_.publish_rate_hz);
  rt::PeriodicClock clock(period_ns, monotonic_ns());
  std::int64_t last_publish = 0;
  while (!service::stop_requested()) {
    clock.wait_next();
    const auto now = monotonic_ns();
    std::lock_guard lock(mutex_);
    supervisor_.tick(now);
    const bool changed = supervisor_.changes() != published_changes_;
    if (changed) {
      const auto& v = supervisor_.verdict();
      // The same FAULT (the arm stops), but a planner that announced the end of its run
      // (MotionResult "run ended") and then fell silent ended normally: not an error.
      const bool planner_ended =
          v.state == SafetyStateId::kFault && v.reason == safety::Reason::kPlannerSilent &&
          planner_end_ns_ != 0 && now - planner_end_ns_ < kPlannerEndGrace_ns;
      const auto log_level = v.state == SafetyStateId::kFault && !planner_ended
                                 ? spdlog::level::err
                                 : spdlog::level::info;
      spdlog::log(log_level, "safety state {} (stop {}, reason {}{}): {}{}",
                  safety::to_string(v.state), safety::to_string(v.category),
                  safety::to_string(v.reason),
                  v.offending_joint > 0 ? ", joint " + std::to_string(v.offending_joint) : "",
                  v.text,
                  planner_ended ? " after the planner announced the end of its run" : "");
      published_changes_ = supervisor_.changes();
    }
    // Half a period of slack: the clock wakes on a grid of `period_ns`, a wake a few µs early
    // would otherwise skip a whole period (50 Hz became 33 Hz).
    if (changed || now - last_publish + period_ns / 2 >= publish_every_ns) {
      publish(realtime_ns());
      last_publish = now;
    }
  }
  spdlog::info(
      "stopping; {} JointState samples had a backwards or repeated seq; {} samples "
      "from writers that are not the gateway, the planner or the joint's controller",
      backwards_state_seq_, foreign_samples_);
  return 0;
}

}  // namespace mrac::supervisor
