#include "arm_sim_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cinttypes>
#include <cstdio>

#include "mrac/can/bus_log.hpp"
#include "mrac/can/bus_uri.hpp"
#include "mrac/common/clock.hpp"
#include "mrac/drive/cia402.hpp"
#include "mrac/msg/wire.hpp"
#include "mrac/service/signals.hpp"

namespace mrac::arm_sim {
namespace {

constexpr std::int64_t kNsPerS = 1'000'000'000;
/// The drives' timers (heartbeats, consumer timeout) run at most this late: on the first frame
/// after they are due (they run on every frame and before every SYNC), else on a wake-up this
/// long after. While SYNC runs the frames carry them and the simulator wakes only for frames;
/// a quick-stop ramp or a fault reaction is ticked at least this often. The ramp is computed
/// from the elapsed time, so 5 ms only bounds the heartbeat jitter (5 % of 100 ms). A 1 ms tick
/// cost more CPU than the physics at 100 Hz, and one every 5 ms a wake-up per 100 Hz cycle
/// (docs/performance.md).
constexpr std::int64_t kTickInterval_ns = 5'000'000;
/// At most this many frames are taken off the bus before the timers run again.
constexpr int kMaxFramesPerBurst = 64;
/// Free-running further behind than this (a stalled process) drops the backlog.
constexpr std::int64_t kMaxFreeRunBacklog_ns = kNsPerS;
/// Drive state changes logged per second at most; the rest are counted.
constexpr int kMaxChangeLinesPerSecond = 20;
/// A burst of foreign datagrams ends after this long without one.
constexpr std::int64_t kForeignBurstQuiet_ns = kNsPerS;

std::int64_t ns_from_s(double s) { return static_cast<std::int64_t>(s * 1e9); }

const char* nmt_name(drive::NmtState state) {
  switch (state) {
    case drive::NmtState::kBootUp:
      return "boot-up";
    case drive::NmtState::kStopped:
      return "stopped";
    case drive::NmtState::kOperational:
      return "operational";
    case drive::NmtState::kPreOperational:
      return "pre-operational";
  }
  return "?";
}

bool is_tpdo(const drive::CanFrame& frame) {
  const drive::CobType type = drive::classify(frame.id).type;
  return type == drive::CobType::kTpdo1 || type == drive::CobType::kTpdo2;
}

std::string iface_for(const std::string& uri) {
  auto parsed = can::parse_bus_uri(uri);
  if (parsed && std::holds_alternative<can::SocketCanUri>(*parsed)) {
    return std::get<can::SocketCanUri>(*parsed).ifname;
  }
  return "caneth0";
}

}  // namespace

ArmSimNode::ArmSimNode(NodeConfig config)
    : config_(std::move(config)),
      rng_(config_.faults.seed),
      foreign_bursts_(kForeignBurstQuiet_ns) {}

Result<void> ArmSimNode::configure() {
  auto core = ArmSimCore::create(config_.core);
  if (!core) {
    return std::unexpected(core.error());
  }
  core_.emplace(std::move(*core));
  period_ns_ = std::max<std::int64_t>(1, ns_from_s(config_.core.period_s));
  auto bus = can::open_bus(config_.bus_uri);
  if (!bus) {
    return std::unexpected(bus.error());
  }
  bus_ = std::move(*bus);
  if (!config_.bus_log.empty()) {
    auto writer = can::BusLogWriter::open(config_.bus_log, iface_for(config_.bus_uri));
    if (!writer) {
      return std::unexpected(writer.error());
    }
    bus_ = std::make_unique<can::BusLoggingBus>(std::move(bus_), std::move(*writer));
  }
  if (config_.faults.tx_faults) {
    auto faulty = can::FaultyBus::create(std::move(bus_), *config_.faults.tx_faults);
    if (!faulty) {
      return std::unexpected(faulty.error());
    }
    faulty_bus_ = faulty->get();
    bus_ = std::move(*faulty);
  }
  return {};
}

bool ArmSimNode::master_lost() const noexcept {
  for (int k = 0; k < kDriveCount; ++k) {
    if (monitoring_at_sync_[static_cast<std::size_t>(k)] &&
        !core_->drive(k).heartbeat_monitoring()) {
      return true;
    }
  }
  return false;
}

std::int64_t ArmSimNode::sync_quiet_allowed_ns() const noexcept {
  return arm_sim::sync_quiet_allowed_ns(config_.sync, seen_sync_, master_lost());
}

std::int64_t ArmSimNode::wait_budget_ns(std::int64_t now_ns) const noexcept {
  const std::int64_t timer_ns = core_->next_timer_ns(now_ns);
  std::int64_t wake_ns =
      timer_ns > INT64_MAX - kTickInterval_ns ? INT64_MAX : timer_ns + kTickInterval_ns;
  wake_ns = std::min(wake_ns, next_injection_ns());
  if (free_running_) {
    wake_ns = std::min(wake_ns, physics_ns_ + period_ns_);
  } else {
    wake_ns = std::min(wake_ns, last_sync_ns_ + sync_quiet_allowed_ns());
  }
  return std::max<std::int64_t>(wake_ns - now_ns, 0);
}

std::int64_t ArmSimNode::next_injection_ns() const noexcept {
  const FaultInjection& f = config_.faults;
  std::int64_t next = INT64_MAX;
  const auto pending = [&](const std::optional<double>& at_s, bool done) {
    if (at_s && !done) {
      next = std::min(next, start_ns_ + ns_from_s(*at_s));
    }
  };
  pending(f.emcy_at_s, emcy_injected_);
  pending(f.tamper_at_s, tampered_);
  pending(f.other_master_at_s, other_master_sent_);
  pending(f.stop_after_s, muted_);
  return next;
}

int ArmSimNode::run() {
  start_ns_ = monotonic_ns();
  last_sync_ns_ = start_ns_;
  physics_ns_ = start_ns_;
  const std::int64_t deadline_ns =
      config_.timeout_s > 0.0 ? start_ns_ + ns_from_s(config_.timeout_s) : INT64_MAX;
  next_stats_ns_ = start_ns_ + ns_from_s(config_.stats_interval_s);
  spdlog::info("simulating 4 drives on {} at a control period of {:.3f} ms (sync timeout {} ms{})",
               bus_->uri(), static_cast<double>(period_ns_) / 1e6,
               config_.sync.sync_timeout_ns / 1'000'000,
               config_.sync.lockstep
                   ? fmt::format("; lock-step: while the master's heartbeat is heard, {} ms",
                                 config_.sync.lockstep_backstop_ns / 1'000'000)
                   : std::string());
  core_->tick(start_ns_);  // boot: every drive sends its boot-up heartbeat
  flush(false);
  log_drive_changes();
  const char* reason = "stop signal";
  while (true) {
    if (service::stop_requested()) {
      break;
    }
    std::int64_t now = monotonic_ns();
    if (now >= deadline_ns) {
      reason = "--timeout";
      break;
    }
    if (max_cycles_reached()) {
      reason = "--max-cycles";
      break;
    }
    can::ReceivedFrame received;
    const std::int64_t budget_ns = std::min(wait_budget_ns(now), deadline_ns - now);
    if (bus_->receive(received, std::chrono::nanoseconds(budget_ns)) == can::BusStatus::kOk) {
      process(received);
      for (int i = 1; i < kMaxFramesPerBurst && !max_cycles_reached(); ++i) {
        if (bus_->receive(received, std::chrono::nanoseconds(0)) != can::BusStatus::kOk) {
          break;
        }
        process(received);
      }
    }
    now = monotonic_ns();
    core_->tick(now);
    inject_faults(now);
    free_run_if_due(now);
    flush(false);
    log_drive_changes();
    log_foreign_datagrams(now);
    log_stats_if_due(now);
  }
  flush(false);
  spdlog::info("stopping ({}) after {:.3f} s", reason,
               static_cast<double>(monotonic_ns() - start_ns_) / 1e9);
  std::printf("mrac-arm-sim summary: %s\n", summary().c_str());  // once, for scripts
  std::fflush(stdout);
  return 0;
}

void ArmSimNode::log_stats_if_due(std::int64_t now_ns) {
  if (config_.stats_interval_s <= 0.0 || now_ns < next_stats_ns_) {
    return;
  }
  next_stats_ns_ = now_ns + ns_from_s(config_.stats_interval_s);
  const can::BusStats bus = bus_->stats();
  const std::uint64_t bad = core_->counts().bad() + bus.malformed_datagrams + bus.foreign_datagrams;
  if (core_->counts().frames == logged_frames_ && bad == logged_bad_) {
    return;  // nothing new
  }
  spdlog::log(bad != logged_bad_ ? spdlog::level::warn : spdlog::level::info, "stats: {}",
              summary());
  logged_frames_ = core_->counts().frames;
  logged_bad_ = bad;
}

void ArmSimNode::log_foreign_datagrams(std::int64_t now_ns) {
  switch (foreign_bursts_.update(bus_->stats().foreign_datagrams, now_ns)) {
    case CountBursts::Edge::kStarted:
      spdlog::warn(
          "datagrams from a sender other than the peer of {} are dropped (another master or a "
          "probe on this port?): foreign_datagrams={}",
          bus_->uri(), foreign_bursts_.total());
      break;
    case CountBursts::Edge::kEnded:
      spdlog::info("foreign datagrams stopped: {} dropped in {:.3f} s, foreign_datagrams={}",
                   foreign_bursts_.burst_count(),
                   static_cast<double>(foreign_bursts_.burst_span_ns()) / 1e9,
                   foreign_bursts_.total());
      break;
    case CountBursts::Edge::kNone:
      break;
  }
}

void ArmSimNode::process(const can::ReceivedFrame& received) noexcept {
  const std::int64_t now = monotonic_ns();
  if (core_->handle(received.frame, now) == FrameOutcome::kSync) {
    run_sync_cycle(now);
  }
}

void ArmSimNode::run_sync_cycle(std::int64_t now_ns) noexcept {
  if (free_running_) {
    free_running_ = false;
    spdlog::info("SYNC is back after {:.1f} ms: the physics follows SYNC again",
                 static_cast<double>(now_ns - last_sync_ns_) / 1e6);
  }
  seen_sync_ = true;
  last_sync_ns_ = now_ns;
  for (int k = 0; k < kDriveCount; ++k) {
    monitoring_at_sync_[static_cast<std::size_t>(k)] = core_->drive(k).heartbeat_monitoring();
  }
  // One datagram: what the timers and the frames before SYNC queued (a heartbeat, an SDO
  // answer), then the TPDOs of all four drives and any EMCY the samples raise (send_batch()
  // starts a second datagram past 16 frames). Only TPDOs are dropped by --drop-tpdo-percent.
  core_->tick(now_ns);
  core_->sync(now_ns);
  flush(true);
}

void ArmSimNode::free_run_if_due(std::int64_t now_ns) noexcept {
  if (!free_running_) {
    if (now_ns - last_sync_ns_ < sync_quiet_allowed_ns()) {
      return;
    }
    free_running_ = true;
    ++counts_.free_run_episodes;
    physics_ns_ = last_sync_ns_;  // the physics stands at the last SYNC (or at start)
    if (seen_sync_) {
      spdlog::warn(
          "no SYNC for {} ms{}: free-running the physics in real time on the drives' "
          "outputs",
          (now_ns - last_sync_ns_) / 1'000'000,
          config_.sync.lockstep
              ? (master_lost() ? " and the master is lost" : " (lock-step backstop)")
              : "");
    } else {
      spdlog::info("no SYNC yet: free-running the physics in real time");
    }
  }
  if (now_ns - physics_ns_ > kMaxFreeRunBacklog_ns) {
    const std::int64_t behind = (now_ns - physics_ns_) / period_ns_;
    counts_.skipped_periods += static_cast<std::uint64_t>(behind);
    physics_ns_ += behind * period_ns_;
    spdlog::warn("the simulator stalled: {} free-run periods skipped", behind);
  }
  while (now_ns - physics_ns_ >= period_ns_) {
    physics_ns_ += period_ns_;
    core_->free_run(now_ns);
  }
}

void ArmSimNode::inject_faults(std::int64_t now_ns) noexcept {
  const double elapsed_s = static_cast<double>(now_ns - start_ns_) / 1e9;
  const FaultInjection& f = config_.faults;
  if (f.emcy_at_s && !emcy_injected_ && elapsed_s >= *f.emcy_at_s &&
      core_->inject_pdo_fault(f.emcy_node, now_ns)) {
    emcy_injected_ = true;
    spdlog::warn("fault injection: drive {} faults (EMCY 0x8210) at {:.3f} s", f.emcy_node,
                 elapsed_s);
  }
  if (f.tamper_at_s && !tampered_ && elapsed_s >= *f.tamper_at_s) {
    tampered_ = true;
    const bool accepted = core_->inject_parameter_change(f.tamper_node, now_ns);
    spdlog::warn("fault injection: another SDO client sets drive {}'s 0x6007 to 0 at {:.3f} s ({})",
                 f.tamper_node, elapsed_s, accepted ? "accepted" : "refused");
  }
  if (f.other_master_at_s && !other_master_sent_ && elapsed_s >= *f.other_master_at_s) {
    other_master_sent_ = true;
    // On a shared bus every node sees it; here the simulator shows the gateway what it saw.
    bus_->send(
        drive::encode_rpdo1(1, {.controlword = 0x000F, .target_voltage_mv = wire::kMaxVoltage_mV}));
    spdlog::warn("fault injection: another master's RPDO to drive 1 at {:.3f} s", elapsed_s);
  }
  if (f.stop_after_s && !muted_ && elapsed_s >= *f.stop_after_s) {
    muted_ = true;
    spdlog::warn("fault injection: the drives fall silent at {:.3f} s (the physics goes on)",
                 elapsed_s);
  }
}

void ArmSimNode::flush(bool drop_tpdos) noexcept {
  std::size_t count = core_->take_tx(tx_);
  if (count == 0) {
    return;
  }
  if (muted_) {
    counts_.muted_frames += count;
    return;
  }
  if (drop_tpdos && config_.faults.drop_tpdo_percent > 0.0) {
    std::size_t kept = 0;
    for (std::size_t i = 0; i < count; ++i) {
      if (is_tpdo(tx_[i]) && percent_(rng_) < config_.faults.drop_tpdo_percent) {
        ++counts_.tpdo_dropped;
        continue;
      }
      tx_[kept++] = tx_[i];
    }
    count = kept;
  }
  if (count > 0) {
    bus_->send_batch(std::span<const drive::CanFrame>(tx_.data(), count));  // errors: stats()
  }
}

void ArmSimNode::log_drive_changes() noexcept {
  for (int j = 0; j < kDriveCount; ++j) {
    const auto& d = core_->drive(j);
    SeenDrive& seen = seen_[static_cast<std::size_t>(j)];
    const bool changed = d.nmt_state() != seen.nmt || d.state() != seen.state ||
                         d.last_emcy_code() != seen.emcy ||
                         d.error_register() != seen.error_register;
    if (!changed) {
      continue;
    }
    seen = {d.nmt_state(), d.state(), d.last_emcy_code(), d.error_register()};
    const std::int64_t now = monotonic_ns();
    if (now - change_window_start_ns_ >= kNsPerS) {
      if (changes_not_logged_ > 0) {
        spdlog::info("({} more drive state changes not logged)", changes_not_logged_);
      }
      change_window_start_ns_ = now;
      changes_logged_in_window_ = 0;
      changes_not_logged_ = 0;
    }
    if (++changes_logged_in_window_ > kMaxChangeLinesPerSecond) {
      ++changes_not_logged_;
      continue;
    }
    const bool faulted = d.state() == drive::DriveState::kFault ||
                         d.state() == drive::DriveState::kFaultReactionActive;
    const auto level =
        faulted || d.error_register() != 0 ? spdlog::level::warn : spdlog::level::info;
    spdlog::log(level,
                "drive {}: NMT {}, {}, statusword 0x{:04X}, last EMCY 0x{:04X}, error "
                "register 0x{:02X}, brake {}",
                j + 1, nmt_name(d.nmt_state()), drive::to_string(d.state()), d.statusword(),
                d.last_emcy_code(), d.error_register(), d.brake_engaged() ? "engaged" : "released");
  }
}

std::string ArmSimNode::summary() const {
  const FrameCounts& c = core_->counts();
  const can::BusStats s = bus_->stats();
  char line[1024];
  std::snprintf(
      line, sizeof(line),
      "cycles=%" PRIu64 " free_run_periods=%" PRIu64 " free_run_episodes=%" PRIu64
      " skipped_periods=%" PRIu64 " datagrams_in=%" PRIu64 " frames_in=%" PRIu64 " syncs=%" PRIu64
      " accepted=%" PRIu64 " ignored=%" PRIu64 " bad_frames=%" PRIu64 " (not_classic=%" PRIu64
      " wrong_dlc=%" PRIu64 " bad_content=%" PRIu64 ") malformed_datagrams=%" PRIu64
      " foreign_datagrams=%" PRIu64 " kernel_drops=%" PRIu64 " receive_errors=%" PRIu64
      " frames_out=%" PRIu64 " datagrams_out=%" PRIu64 " send_errors=%" PRIu64
      " invalid_out=%" PRIu64 " tx_overflows=%" PRIu64 " tpdo_dropped=%" PRIu64
      " muted_frames=%" PRIu64 " tx_faults=%" PRIu64,
      core_->sync_periods(), core_->free_run_periods(), counts_.free_run_episodes,
      counts_.skipped_periods, s.datagrams_received, c.frames, c.syncs, c.accepted, c.ignored,
      c.bad(), c.not_classic, c.wrong_dlc, c.bad_content, s.malformed_datagrams,
      s.foreign_datagrams, s.queue_overflows, s.receive_errors, s.frames_sent, s.datagrams_sent,
      s.send_errors, s.invalid_frames, core_->tx_overflows(), counts_.tpdo_dropped,
      counts_.muted_frames,
      faulty_bus_ == nullptr
          ? 0
          : faulty_bus_->sent_faults().dropped + faulty_bus_->sent_faults().corrupted +
                faulty_bus_->sent_faults().dlc_changed + faulty_bus_->sent_faults().injected +
                faulty_bus_->sent_faults().duplicated + faulty_bus_->sent_faults().delayed);
  return line;
}

}  // namespace mrac::arm_sim
