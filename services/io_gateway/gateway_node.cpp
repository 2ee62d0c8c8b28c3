#include "gateway_node.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <thread>

#include "mrac/common/clock.hpp"
#include "mrac/common/units.hpp"
#include "mrac/rt/periodic_clock.hpp"
#include "mrac/service/dds_setup.hpp"
#include "mrac/service/exit_codes.hpp"
#include "mrac/service/signals.hpp"

namespace mrac::gateway {
namespace {

using drive::DriveRequest;
using drive::DriveState;

constexpr auto kUnknownState = static_cast<std::uint8_t>(wire::DriveStateId::kUnknown);

constexpr std::int64_t kStatusPeriod_ns = 100'000'000;      // GatewayStatus at 10 Hz
constexpr std::int64_t kRebringUpRetry_ns = 1'000'000'000;  // a failed re-bring-up, again
// Before the first cycle: how often the matched peers are counted, and how long the
// controllers' readers get afterwards to match the gateway's writers too.
constexpr auto kPeerPollInterval = std::chrono::milliseconds(10);
constexpr auto kReaderMatchGrace = std::chrono::milliseconds(300);
// In lock-step: the TPDOs are awaited this long, and the JointStates of the joints whose
// command is missing are sent again this often. A lost sample then costs about 50 ms, inside
// the supervisor's silence bound and the simulator's SYNC timeout (100 ms each at 100 Hz),
// past which the run would stop or the physics free-run; and a cycle that is merely slow (a
// starved process: up to 93 ms measured at load ~8) gets few copies, each of them signed or
// encrypted under DDS Security.
constexpr std::int64_t kLockstepRxWindow_ns = 200'000'000;
constexpr std::int64_t kLockstepResendPeriod_ns = 50'000'000;
// Otherwise the TPDOs are awaited for this share of the period.
constexpr double kRxWindowFraction = 0.5;
// The longest single wait for a command, so that a missed wake-up costs at most this.
constexpr std::int64_t kCommandWaitSlice_ns = 50'000'000;
// A joint's command writer silent this many cycles, and at least kMinOwnerTimeout_ns, may be
// replaced by another (a restarted controller).
constexpr std::int64_t kOwnerTimeoutCycles = 10;
constexpr std::int64_t kMinOwnerTimeout_ns = 100'000'000;

std::int64_t thread_cpu_ns() noexcept { return clock_ns(CLOCK_THREAD_CPUTIME_ID); }

}  // namespace

GatewayNode::GatewayNode(dds::Participant& participant, BusMaster& bus, const GatewayConfig& config)
    : participant_(participant),
      bus_(bus),
      config_(config),
      period_ns_(static_cast<std::int64_t>(1e9 / config.rate_hz)),
      gate_({.safety_timeout_ns = ns_from_s(config.safety_timeout_s)}),
      policy_({.max_late_cycles = config.max_late_cycles,
               .stop_timeout_ns = ns_from_s(config.stop_timeout_s),
               .still_velocity_rad_s = config.still_velocity_rad_s}) {
  for (int i = 0; i < kDriveCount; ++i) {
    auto& name = config_.controller_names[static_cast<std::size_t>(i)];
    if (name.empty()) {
      name = service::joint_process_name(i + 1);
    }
  }
  if (config_.supervisor_name.empty()) {
    config_.supervisor_name = "mrac-supervisor";
  }
  for (int i = 0; i < kDriveCount; ++i) {
    states_[static_cast<std::size_t>(i)].joint_id(static_cast<std::uint32_t>(i + 1));
  }
  inbox_.set_owner_timeout_ns(std::max(kOwnerTimeoutCycles * period_ns_, kMinOwnerTimeout_ns));
}

Result<void> GatewayNode::configure() {
  const auto loop = dds::loop_qos(std::chrono::nanoseconds(period_ns_));
  auto state_pubs = dds::joint_publishers<msg::JointState, kDriveCount>(participant_, loop);
  if (!state_pubs) {
    return std::unexpected(state_pubs.error());
  }
  state_pubs_ = std::move(*state_pubs);
  auto status_pub = dds::Publisher<msg::GatewayStatus>::create(
      participant_, {dds::QosPreset::kStatus, {}, {}, {}});
  if (!status_pub) {
    return std::unexpected(status_pub.error());
  }
  status_pub_ = std::move(*status_pub);

  for (std::size_t i = 0; i < controller_peers_.size(); ++i) {
    controller_peers_[i] = &participant_.watch_name(config_.controller_names[i]);
    if (config_.standby[i]) {
      backup_peers_[i] = &participant_.watch_name(config_.controller_names[i] + "-backup");
    }
  }
  supervisor_peers_ = &participant_.watch_name(config_.supervisor_name);

  // One reader per joint, in the joint's partition: under DDS Security only that joint's
  // controller may write JointCommand there (docs/security.md), so a command is accepted for
  // joint N only when it came in partition jointN with joint_id N; any other joint_id is
  // foreign (rejected and counted).
  for (int partition_joint = 1; partition_joint <= kDriveCount; ++partition_joint) {
    dds::SubscriberCallbacks<msg::JointCommand> on_command;
    on_command.on_sample = [this, partition_joint](const msg::JointCommand& c,
                                                   const dds::SampleMeta& meta) {
      const std::uint32_t j = c.joint_id();
      CommandSource source = CommandSource::kForeign;
      if (j == static_cast<std::uint32_t>(partition_joint)) {
        const dds::NamedPeers* backup = backup_peers_[j - 1];
        if (controller_peers_[j - 1]->contains(meta.writer_participant)) {
          source = CommandSource::kPrimary;
        } else if (backup != nullptr && backup->contains(meta.writer_participant)) {
          source = CommandSource::kBackup;
        }
      }
      inbox_.offer(j, c.seq(), c.voltage_v(), meta.writer_id, source, monotonic_ns());
      // Fast DDS 2.9.1 delivers a participant's samples from the receive thread of its one
      // user-data locator, so the four readers' listeners do not run concurrently.
      command_transit_.add(realtime_ns() - c.stamp_ns());
    };
    auto in_partition = loop;
    in_partition.partition = dds::joint_partition(partition_joint);
    auto command_sub =
        dds::Subscriber<msg::JointCommand>::create(participant_, in_partition, on_command);
    if (!command_sub) {
      return std::unexpected(command_sub.error());
    }
    command_subs_[static_cast<std::size_t>(partition_joint - 1)] = std::move(*command_sub);
  }

  dds::SubscriberCallbacks<msg::SafetyState> on_safety;
  on_safety.on_sample = [this](const msg::SafetyState& s, const dds::SampleMeta& meta) {
    const std::int64_t now = monotonic_ns();
    if (!supervisor_peers_->contains(meta.writer_participant)) {
      // A writer whose participant is not reported yet is not judged (start-up race).
      if (participant_.known_peers().contains(meta.writer_participant)) {
        foreign_safety_.fetch_add(1, std::memory_order_relaxed);
      }
      return;
    }
    // One supervisor writer at a time; a silent one may be replaced (a restarted supervisor).
    const std::uint64_t writer = safety_writer_.load(std::memory_order_relaxed);
    if (writer != meta.writer_id) {
      const std::int64_t seen = safety_seen_ns_.load(std::memory_order_relaxed);
      if (writer != 0 && now - seen <= ns_from_s(config_.safety_timeout_s)) {
        foreign_safety_.fetch_add(1, std::memory_order_relaxed);
        return;
      }
      safety_writer_.store(meta.writer_id, std::memory_order_relaxed);
    }
    safety_category_.store(s.stop_category(), std::memory_order_relaxed);
    safety_state_.store(s.state(), std::memory_order_relaxed);
    safety_seen_ns_.store(now, std::memory_order_release);
  };
  dds::TopicQos safety_qos{dds::QosPreset::kState, {}, {}, {}};
  auto safety_sub = dds::Subscriber<msg::SafetyState>::create(participant_, safety_qos, on_safety);
  if (!safety_sub) {
    return std::unexpected(safety_sub.error());
  }
  safety_sub_ = std::move(*safety_sub);

  // Resets: only one that the gateway itself received lifts its latched stop (SafetyGate).
  dds::SubscriberCallbacks<msg::SafetyCommand> on_reset;
  on_reset.on_sample = [this](const msg::SafetyCommand& c, const dds::SampleMeta&) {
    const std::int64_t age_ns = realtime_ns() - c.stamp_ns();
    const auto max_age_ns = ns_from_s(config_.reset_max_age_s);
    if (c.command() != wire::kCommandReset || c.request_id() == 0 || age_ns > max_age_ns ||
        age_ns < -max_age_ns) {
      return;
    }
    reset_received_ns_.store(monotonic_ns(), std::memory_order_relaxed);
    reset_id_.store(c.request_id(), std::memory_order_release);
  };
  auto reset_sub = dds::Subscriber<msg::SafetyCommand>::create(
      participant_, {dds::QosPreset::kCommand, {}, {}, {}}, on_reset);
  if (!reset_sub) {
    return std::unexpected(reset_sub.error());
  }
  reset_sub_ = std::move(*reset_sub);
  return {};
}

bool GatewayNode::drive_lost(int index, std::int64_t now_ns) const noexcept {
  const auto& proxy = bus_.proxy(index);
  return gateway::drive_lost(proxy.state().has_value(), proxy.gap_cycles(), config_.tpdo_gap_cycles,
                             proxy.heartbeat_age_ns(now_ns),
                             ns_from_s(config_.drive_heartbeat_timeout_s));
}

void GatewayNode::publish_states(std::uint64_t seq, std::int64_t sync_stamp_ns) noexcept {
  const std::int64_t now = monotonic_ns();
  bool all_enabled = true;
  for (int i = 0; i < kDriveCount; ++i) {
    const auto& proxy = bus_.proxy(i);
    all_enabled &= proxy.state() == DriveState::kOperationEnabled && bus_.fresh(i);
  }
  for (int i = 0; i < kDriveCount; ++i) {
    const auto& proxy = bus_.proxy(i);
    const auto& fb = proxy.feedback();
    auto& s = states_[static_cast<std::size_t>(i)];
    const double rad_per_count = rad_from_deg(bus_.resolution_deg(i));
    const bool lost = drive_lost(i, now);
    cycle_in_.joints[static_cast<std::size_t>(i)].lost = lost;
    cycle_in_.joints[static_cast<std::size_t>(i)].velocity_rad_s =
        fb.velocity_counts_s * rad_per_count;
    s.seq(seq);
    s.sync_stamp_ns(sync_stamp_ns);
    s.position_counts(fb.position_counts);
    s.velocity_counts_s(fb.velocity_counts_s);
    s.position_rad(fb.position_counts * rad_per_count);
    s.velocity_rad_s(fb.velocity_counts_s * rad_per_count);
    s.applied_voltage_v(fb.voltage_mv / 1000.0);
    s.current_a(fb.current_ma / 1000.0);
    s.statusword(fb.statusword);
    s.drive_state(lost || !proxy.state() ? kUnknownState
                                         : static_cast<std::uint8_t>(*proxy.state()));
    s.flags(static_cast<std::uint8_t>(
        (bus_.fresh(i) ? 0U : wire::kFlagHeld) | (all_enabled ? wire::kFlagAllEnabled : 0U) |
        (policy_.controller_lost(i) ? wire::kFlagControllerLost : 0U)));
    s.stamp_ns(realtime_ns());
    state_pubs_[static_cast<std::size_t>(i)]->write(s);
  }
}

void GatewayNode::wait_for_peers() {
  // A best-effort JointState published before a controller matched is lost for good; in
  // lock-step that would stall the first cycle.
  const std::int64_t deadline = monotonic_ns() + ns_from_s(config_.peer_timeout_s);
  const auto state_readers = [this] {
    int joints = 0;
    for (std::size_t i = 0; i < state_pubs_.size(); ++i) {
      joints += state_pubs_[i]->has_reader_of(service::joint_process_name(static_cast<int>(i) + 1))
                    ? 1
                    : 0;
    }
    return joints;
  };
  // Lock-step time must not start before the observer reads it: otherwise its first recorded
  // cycle, and the run's seq0 as mrac-report finds it, depend on the discovery time.
  const bool wait_for_observer = config_.lockstep && !config_.lockstep_observer.empty();
  const auto observer_matched = [this, wait_for_observer] {
    if (!wait_for_observer) {
      return true;
    }
    for (const auto& pub : state_pubs_) {
      if (!pub->has_reader_of(config_.lockstep_observer)) {
        return false;
      }
    }
    return true;
  };
  const auto command_writers = [this] {
    std::int32_t matched = 0;
    for (const auto& sub : command_subs_) {
      matched += sub->stats().matched;
    }
    return matched;
  };
  while (command_writers() < config_.expected_controllers ||
         state_readers() < config_.expected_controllers || !observer_matched()) {
    if (service::stop_requested()) {
      return;
    }
    if (monotonic_ns() > deadline) {
      spdlog::warn(
          "only {} JointCommand writers and {} controllers' JointState readers matched{} "
          "after {} s; cycling anyway",
          command_writers(), state_readers(),
          observer_matched() ? "" : ", and not " + config_.lockstep_observer + "'s readers",
          config_.peer_timeout_s);
      return;
    }
    bus_.keep_alive();  // the drives watch the master heartbeat, however long this takes
    std::this_thread::sleep_for(kPeerPollInterval);
  }
  for (const auto grace_end = std::chrono::steady_clock::now() + kReaderMatchGrace;
       std::chrono::steady_clock::now() < grace_end;) {
    bus_.keep_alive();
    std::this_thread::sleep_for(kPeerPollInterval);
  }
  spdlog::info("{} controllers{} matched; starting the cycle", command_writers(),
               wait_for_observer ? " and " + config_.lockstep_observer : "");
}

bool GatewayNode::wait_for_commands(std::uint64_t seq, std::int64_t deadline_ns) noexcept {
  std::int64_t next_resend = monotonic_ns() + kLockstepResendPeriod_ns;
  while (!inbox_.complete(seq)) {
    if (config_.lockstep && monotonic_ns() >= next_resend) {
      // Best effort may lose a sample; the same JointState again is not a substitute command.
      // It also asks the planner for this cycle's setpoints again (a controller that matched
      // it late, or a lost setpoint), and a controller that answered for its command again.
      for (std::size_t i = 0; i < states_.size(); ++i) {
        std::int16_t mv = 0;
        if (!inbox_.take(static_cast<int>(i), seq, mv)) {
          // A new stamp: a controller rejects a sample older than its max age (0.5 s), and a
          // lock-step cycle may wait longer (a controller waiting for the recorder).
          states_[i].stamp_ns(realtime_ns());
          state_pubs_[i]->write(states_[i]);
        }
      }
      next_resend += kLockstepResendPeriod_ns;
    }
    if (config_.lockstep) {
      bus_.keep_alive();  // a lock-step cycle may wait seconds; the drives watch the master
    }
    const std::uint32_t seen = inbox_.signal().count();
    if (inbox_.complete(seq)) {
      break;
    }
    const std::int64_t left = deadline_ns - monotonic_ns();
    if (left <= 0 || service::stop_requested()) {
      return false;
    }
    const std::int64_t slice = config_.lockstep ? kLockstepResendPeriod_ns : kCommandWaitSlice_ns;
    inbox_.signal().wait_for(seen, std::min<std::int64_t>(left, slice));
  }
  return true;
}

SafetyInput GatewayNode::safety_input() const noexcept {
  SafetyInput in;
  in.reset_id = reset_id_.load(std::memory_order_acquire);
  in.reset_received_ns = reset_received_ns_.load(std::memory_order_relaxed);
  in.received_ns = safety_seen_ns_.load(std::memory_order_acquire);
  in.state = static_cast<safety::SafetyStateId>(safety_state_.load(std::memory_order_relaxed));
  in.category = static_cast<safety::StopCategory>(safety_category_.load(std::memory_order_relaxed));
  in.foreign_samples = foreign_safety_.load(std::memory_order_relaxed);
  return in;
}

// The gateway's own faults: a second controller for a joint, the bus findings (drive
// parameters, another master, a rebooted drive). Each latches a stop until a reset.
void GatewayNode::check_faults() noexcept {
  for (int i = 0; i < kDriveCount; ++i) {
    if (inbox_.take_second_controller(i)) {
      gate_.raise(safety::Reason::kSecondController, i + 1);
    }
  }
  const BusFinding finding = bus_.take_finding();
  if (finding.reason != safety::Reason::kNone) {
    gate_.raise(finding.reason, finding.node);
    last_finding_ = finding;
  }
}

void GatewayNode::log_fault_once() {
  const safety::Reason reason = gate_.fault_reason();
  if (reason == logged_fault_) {
    return;
  }
  logged_fault_ = reason;
  if (reason == safety::Reason::kNone) {
    return;
  }
  const BusFinding& f = last_finding_;
  spdlog::error("gateway fault {} ({}), joint {}: stopping until a reset{}",
                static_cast<int>(reason), safety::to_string(reason), gate_.fault_joint(),
                f.reason == reason
                    ? fmt::format(" (object 0x{:04X} sub {} read 0x{:X}, expected 0x{:X}; COB-ID "
                                  "0x{:03X})",
                                  f.index, f.sub_index, f.value, f.expected, f.cob_id)
                    : std::string());
}

void GatewayNode::decide(std::uint64_t seq, Mode mode,
                         std::array<std::uint16_t, kDriveCount>& controlwords,
                         std::array<std::int16_t, kDriveCount>& voltages_mv) noexcept {
  cycle_in_.now_ns = monotonic_ns();
  cycle_in_.mode = mode;
  for (int i = 0; i < kDriveCount; ++i) {
    auto& j = cycle_in_.joints[static_cast<std::size_t>(i)];
    j.command_arrived = inbox_.take(i, seq, j.command_mv);
    j.drive_state = bus_.proxy(i).state();
  }
  policy_.step(cycle_in_, cycle_out_);
  for (int i = 0; i < kDriveCount; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const JointCycleOutput& o = cycle_out_.joints[k];
    joints_[k].late += o.late ? 1U : 0U;
    late_commands_ += o.late ? 1U : 0U;
    joints_[k].substituted += o.substituted ? 1U : 0U;
    voltages_mv[k] = o.voltage_mv;
    controlwords[k] = bus_.proxy(i).next_controlword(o.request);
  }
}

void GatewayNode::publish_status(std::uint64_t seq) noexcept {
  const std::int64_t now = monotonic_ns();
  auto& drives = status_.drives();
  for (int i = 0; i < kDriveCount; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const auto& proxy = bus_.proxy(i);
    const auto c = inbox_.counters(i);
    auto& d = drives[k];
    d.joint_id(static_cast<std::uint32_t>(i + 1));
    d.drive_state(states_[k].drive_state());
    d.nmt_state(proxy.nmt_state() ? static_cast<std::uint8_t>(*proxy.nmt_state())
                                  : wire::kNmtStateUnknown);
    d.statusword(proxy.feedback().statusword);
    d.last_emcy_code(proxy.last_emcy_code());
    d.heartbeat_age_ns(proxy.heartbeat_age_ns(now).value_or(-1));
    d.tpdo_gaps(proxy.tpdo1_gap().missed + proxy.tpdo2_gap().missed);
    d.late_commands(joints_[k].late);
    d.substituted_commands(joints_[k].substituted);
    d.rejected_commands(c.bad_joint + c.non_finite + c.out_of_range + c.not_owner + c.future_cycle +
                        c.foreign);
    d.foreign_commands(c.foreign);
    const OwnerReport owner = inbox_.owner_report(i);
    d.active_controller(owner.active);
    d.controller_switches(owner.switches);
    d.last_switch_ns(owner.last_switch_ns == 0 ? 0 : realtime_ns() - (now - owner.last_switch_ns));
  }
  const auto bs = bus_.bus_stats();
  status_.seq(seq);
  status_.stamp_ns(realtime_ns());
  status_.writer_seq(++status_seq_);
  status_.frames_sent(bus_.stats().frames_sent);
  status_.frames_received(bus_.stats().frames_received);
  status_.malformed_datagrams(bs.malformed_datagrams);
  status_.invalid_frames(bus_.stats().bad_frames);
  status_.unknown_frames(bus_.stats().unknown_frames);
  status_.cycles(cycles_);
  status_.missed_cycles(missed_cycles_);
  status_.cycle_time_max_ns(window_cycle_cpu_max_ns_);
  status_.jitter_max_ns(window_jitter_max_ns_);
  status_.safety_input_state(safety_state_.load());
  status_.stopping(policy_.mode() == Mode::kRun || policy_.mode() == Mode::kHold ? 0 : 1);
  status_.latched(gate_.latched() ? 1 : 0);
  status_.fault_reason(static_cast<std::uint32_t>(gate_.fault_reason()));
  status_.fault_joint(static_cast<std::uint8_t>(gate_.fault_joint()));
  status_.foreign_datagrams(bs.foreign_datagrams);
  status_.foreign_safety_samples(foreign_safety_.load(std::memory_order_relaxed));
  status_.parameter_reads(bus_.audit().reads_matched());
  status_.parameter_rounds(bus_.audit().rounds());
  status_pub_->write(status_);
  window_cycle_cpu_max_ns_ = 0;
  window_jitter_max_ns_ = 0;
}

void GatewayNode::shutdown_drives() noexcept {
  std::array<std::uint16_t, kDriveCount> controlwords{};
  std::array<std::int16_t, kDriveCount> voltages{};
  for (int i = 0; i < kDriveCount; ++i) {
    controlwords[static_cast<std::size_t>(i)] =
        bus_.proxy(i).next_controlword(DriveRequest::kDisableVoltage);
  }
  bus_.send_commands(controlwords, voltages, false);
}

void GatewayNode::start() {
  wait_for_peers();
  clock_.emplace(period_ns_, monotonic_ns());
}

bool GatewayNode::cycle() {
  if (service::stop_requested() || (config_.max_cycles != 0 && seq_ >= config_.max_cycles)) {
    return false;
  }
  if (!config_.lockstep) {
    const std::int64_t late = clock_->wait_next();
    jitter_.add(late);
    window_jitter_max_ns_ = std::max(window_jitter_max_ns_, late);
  }
  const std::int64_t cpu0 = thread_cpu_ns();
  const std::uint64_t seq = ++seq_;
  inbox_.open_cycle(seq);
  const std::int64_t sync_stamp = next_sync_stamp_ != 0 ? next_sync_stamp_ : bus_.send_sync();
  const std::int64_t sync_mono = bus_.last_sync_monotonic_ns();
  const std::int64_t rx_window =
      config_.lockstep
          ? kLockstepRxWindow_ns
          : static_cast<std::int64_t>(kRxWindowFraction * static_cast<double>(period_ns_));
  bus_.collect_tpdos(sync_mono + rx_window);
  const std::int64_t pub0 = thread_cpu_ns();
  publish_states(seq, sync_stamp);
  publish_cpu_.add(thread_cpu_ns() - pub0);
  const std::int64_t cpu_before_wait = thread_cpu_ns();

  const std::int64_t deadline =
      config_.lockstep ? sync_mono + ns_from_s(config_.lockstep_timeout_s)
                       : sync_mono + static_cast<std::int64_t>(config_.budget_fraction *
                                                               static_cast<double>(period_ns_));
  const bool complete = wait_for_commands(seq, deadline);
  const std::int64_t cpu_after_wait = thread_cpu_ns();
  if (!complete && service::stop_requested()) {
    return false;  // interrupted by shutdown: not a late command; finish() stops the drives
  }
  if (!complete && config_.lockstep) {
    report_lockstep_timeout(seq);
    return false;
  }
  bus_.poll();
  check_faults();
  decide(seq, gate_.step(safety_input(), monotonic_ns()), controlwords_, voltages_);
  const bool continue_lockstep = config_.lockstep && !service::stop_requested() &&
                                 (config_.max_cycles == 0 || seq < config_.max_cycles);
  next_sync_stamp_ = bus_.send_commands(controlwords_, voltages_, continue_lockstep);
  latency_.add(monotonic_ns() - sync_mono);
  ++cycles_;
  const std::int64_t cycle_cpu = (thread_cpu_ns() - cpu0) - (cpu_after_wait - cpu_before_wait);
  cycle_cpu_.add(cycle_cpu);
  window_cycle_cpu_max_ns_ = std::max(window_cycle_cpu_max_ns_, cycle_cpu);
  const std::int64_t now = monotonic_ns();
  // A new fault of the gateway's own goes out at once: the supervisor must name it before the
  // stop it causes shows in JointState as a drive leaving Operation enabled.
  const bool fault_changed = gate_.fault_reason() != logged_fault_;
  if (now >= next_status_ns_ || fault_changed) {
    publish_status(seq);
    next_status_ns_ = now + kStatusPeriod_ns;
  }
  log_fault_once();
  std::array<std::uint16_t, kDriveCount> emcy_codes{};
  for (int i = 0; i < kDriveCount; ++i) {
    emcy_codes[static_cast<std::size_t>(i)] = bus_.proxy(i).last_emcy_code();
  }
  drive_log_.update(cycle_in_, cycle_out_, policy_, gate_, emcy_codes);
  if (gate_.latched() && any_drive_rebooted() && now >= next_rebring_up_ns_) {
    bring_up_rebooted_drives(now);
  }
  return true;
}

bool GatewayNode::any_drive_rebooted() const noexcept {
  for (int i = 0; i < kDriveCount; ++i) {
    if (bus_.rebooted(i)) {
      return true;
    }
  }
  return false;
}

// A drive that booted again (a power cycle, a restarted simulator) lost its configuration.
// While the stop is held, the gateway configures it again, so that a reset can lift the stop.
// Set-up code inside the loop: it blocks for the SDO round trips of that drive only.
void GatewayNode::bring_up_rebooted_drives(std::int64_t now_ns) {
  if (auto ok = bus_.bring_up_rebooted(); !ok) {
    spdlog::warn("bring-up of a rebooted drive failed (retrying in 1 s): {}", ok.error().message);
    next_rebring_up_ns_ = now_ns + kRebringUpRetry_ns;
    return;
  }
  spdlog::info("rebooted drives configured again; a reset lets the arm move");
}

void GatewayNode::report_lockstep_timeout(std::uint64_t seq) {
  std::string missing;
  std::int16_t mv = 0;
  for (int i = 0; i < kDriveCount; ++i) {
    if (!inbox_.take(i, seq, mv)) {
      missing += (missing.empty() ? "" : ", ") + std::to_string(i + 1);
    }
  }
  spdlog::error("lock-step timeout: no command for cycle {} from joint(s) {} within {} s", seq,
                missing, config_.lockstep_timeout_s);
  ++missed_cycles_;
  exit_code_ = service::kExitTimeout;
}

int GatewayNode::finish() {
  shutdown_drives();
  for (auto& sub : command_subs_) {
    sub.reset();  // no more command_transit_ samples while the stats are written
  }
  write_stats();
  spdlog::info("stopped after {} cycles: {} late commands, {} missed cycles, {} skipped periods",
               cycles_, late_commands_, missed_cycles_, clock_ ? clock_->skipped_cycles() : 0);
  return exit_code_;
}

int GatewayNode::run() {
  start();
  while (cycle()) {
  }
  return finish();
}

void GatewayNode::write_stats() const {
  if (config_.stats_json.empty()) {
    return;
  }
  std::ofstream out(config_.stats_json);
  const auto dump = [&](const char* name, const rt::LatencyStats& stats, bool last) {
    const auto p = stats.percentiles(1000.0);
    out << "  \"" << name << "\": {\"count\": " << p.count << ", \"p50\": " << p.p50
        << ", \"p90\": " << p.p90 << ", \"p99\": " << p.p99 << ", \"p999\": " << p.p999
        << ", \"max\": " << p.max << ", \"mean\": " << p.mean << "}" << (last ? "\n" : ",\n");
  };
  out << "{\n  \"rate_hz\": " << config_.rate_hz
      << ",\n  \"lockstep\": " << (config_.lockstep ? "true" : "false")
      << ",\n  \"cycles\": " << cycles_ << ",\n  \"late_commands\": " << late_commands_
      << ",\n  \"missed_cycles\": " << missed_cycles_ << ",\n";
  dump("latency_us", latency_, false);
  dump("jitter_us", jitter_, false);
  dump("cycle_cpu_us", cycle_cpu_, false);
  dump("publish_cpu_us", publish_cpu_, false);
  dump("command_transit_us", command_transit_, true);
  out << "}\n";
}

}  // namespace mrac::gateway
