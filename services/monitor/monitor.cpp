#include "monitor.hpp"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>

#include "mrac/common/clock.hpp"
#include "mrac/msg/wire.hpp"
#include "mrac/service/signals.hpp"
#include "mrac/service/stop_wait.hpp"

namespace mrac::monitor {
namespace {

// --once: how often the view is checked for completeness.
constexpr auto kPoll = std::chrono::milliseconds(20);

template <class T, class Handler>
Result<std::unique_ptr<dds::Subscriber<T>>> make_reader(dds::Participant& participant,
                                                        dds::QosPreset preset, Handler handler) {
  dds::TopicQos qos;
  qos.preset = preset;
  dds::SubscriberCallbacks<T> callbacks;
  callbacks.on_sample = [handler](const T& sample, const dds::SampleMeta& meta) {
    handler(sample, meta);
  };
  return dds::Subscriber<T>::create(participant, qos, std::move(callbacks));
}

}  // namespace

Monitor::Monitor(MonitorOptions options, std::uint32_t domain_id) : options_(options) {
  view_.domain_id = domain_id;
}

Monitor::~Monitor() {
  // Readers first: no callback may run into a half-destroyed monitor.
  state_reader_.reset();
  setpoint_reader_.reset();
  command_reader_.reset();
  status_reader_.reset();
  safety_reader_.reset();
  gateway_reader_.reset();
}

Result<std::unique_ptr<Monitor>> Monitor::create(dds::Participant& participant,
                                                 const MonitorOptions& options) {
  std::unique_ptr<Monitor> self(new Monitor(options, participant.config().domain_id));
  Monitor* m = self.get();
  // Status preset: best effort, no deadline, so it matches the loop and status writers.
  using dds::QosPreset;
  auto state =
      make_reader<msg::JointState>(participant, QosPreset::kStatus,
                                   [m](const auto& s, const auto& meta) { m->on_state(s, meta); });
  if (!state) {
    return std::unexpected(state.error());
  }
  self->state_reader_ = std::move(*state);
  auto setpoint = make_reader<msg::JointSetpoint>(
      participant, QosPreset::kStatus,
      [m](const auto& s, const auto& meta) { m->on_setpoint(s, meta); });
  if (!setpoint) {
    return std::unexpected(setpoint.error());
  }
  self->setpoint_reader_ = std::move(*setpoint);
  auto command = make_reader<msg::JointCommand>(
      participant, QosPreset::kStatus,
      [m](const auto& s, const auto& meta) { m->on_command(s, meta); });
  if (!command) {
    return std::unexpected(command.error());
  }
  self->command_reader_ = std::move(*command);
  auto status = make_reader<msg::ControllerStatus>(
      participant, QosPreset::kStatus,
      [m](const auto& s, const auto& meta) { m->on_status(s, meta); });
  if (!status) {
    return std::unexpected(status.error());
  }
  self->status_reader_ = std::move(*status);
  auto safety = make_reader<msg::SafetyState>(
      participant, QosPreset::kState,
      [m](const auto& s, const auto& meta) { m->on_safety(s, meta); });
  if (!safety) {
    return std::unexpected(safety.error());
  }
  self->safety_reader_ = std::move(*safety);
  auto gateway = make_reader<msg::GatewayStatus>(
      participant, QosPreset::kStatus,
      [m](const auto& s, const auto& meta) { m->on_gateway(s, meta); });
  if (!gateway) {
    return std::unexpected(gateway.error());
  }
  self->gateway_reader_ = std::move(*gateway);
  return self;
}

JointView* Monitor::joint(std::uint32_t joint_id) {
  return joint_id >= 1 && joint_id <= kJoints ? &view_.joints[joint_id - 1] : nullptr;
}

void Monitor::on_state(const msg::JointState& s, const dds::SampleMeta& /*meta*/) {
  std::lock_guard lock(mutex_);
  if (auto* j = joint(s.joint_id())) {
    j->state = s;
    j->has_state = true;
    j->state_received_ns = monotonic_ns();
    sync_stamps_[s.joint_id() - 1][s.seq() % kSyncRing] = {s.seq(), s.sync_stamp_ns()};
  }
}

void Monitor::on_setpoint(const msg::JointSetpoint& s, const dds::SampleMeta& meta) {
  std::lock_guard lock(mutex_);
  if (auto* j = joint(s.joint_id())) {
    j->setpoint = s;
    j->has_setpoint = true;
    view_.planner.saw(meta.writer_participant, monotonic_ns());
  }
}

void Monitor::on_command(const msg::JointCommand& s, const dds::SampleMeta& /*meta*/) {
  std::lock_guard lock(mutex_);
  auto* j = joint(s.joint_id());
  if (j == nullptr) {
    return;
  }
  j->command = s;
  j->has_command = true;
  const SyncStamp& sync = sync_stamps_[s.joint_id() - 1][s.seq() % kSyncRing];
  if (sync.seq != s.seq() || sync.sync_stamp_ns == 0) {
    ++j->unmatched_commands;
    return;
  }
  auto& latency = j->latency;
  latency.last_ns = s.stamp_ns() - sync.sync_stamp_ns;
  latency.max_ns = std::max(latency.max_ns, latency.last_ns);
  latency.sum_ns += latency.last_ns;
  ++latency.count;
}

void Monitor::on_status(const msg::ControllerStatus& s, const dds::SampleMeta& meta) {
  std::lock_guard lock(mutex_);
  if (auto* j = joint(s.joint_id())) {
    if ((s.status_bits() & wire::kBitStandby) != 0) {
      // A standby's status is not the primary's restart; its commands show in GatewayStatus.
      j->standby_seen_ns = monotonic_ns();
      return;
    }
    j->status = s;
    j->has_status = true;
    j->controller.saw(meta.writer_participant, monotonic_ns());
  }
}

void Monitor::on_safety(const msg::SafetyState& s, const dds::SampleMeta& meta) {
  std::lock_guard lock(mutex_);
  view_.safety = s;
  view_.has_safety = true;
  view_.safety_received_ns = monotonic_ns();
  view_.supervisor.saw(meta.writer_participant, view_.safety_received_ns);
}

void Monitor::on_gateway(const msg::GatewayStatus& s, const dds::SampleMeta& meta) {
  std::lock_guard lock(mutex_);
  view_.gateway = s;
  view_.has_gateway = true;
  view_.gateway_received_ns = monotonic_ns();
  view_.gateway_process.saw(meta.writer_participant, view_.gateway_received_ns);
}

View Monitor::snapshot() const {
  std::lock_guard lock(mutex_);
  return view_;
}

int Monitor::run(std::FILE* out) {
  if (options_.once) {
    const auto deadline = std::chrono::steady_clock::now() +
                          std::chrono::duration<double>(options_.discovery_timeout_s);
    while (std::chrono::steady_clock::now() < deadline && !service::stop_requested() &&
           !snapshot().complete()) {
      service::sleep_until_stop_or(std::chrono::steady_clock::now() + kPoll);
    }
    const View view = snapshot();
    const std::string text =
        options_.json ? render_json(view, monotonic_ns()) + "\n" : render(view, monotonic_ns());
    std::fputs(text.c_str(), out);
    std::fflush(out);
    if (view.empty()) {
      std::fprintf(stderr,
                   "mrac-monitor: nothing received on DDS domain %u within %.1f s: is the arm "
                   "running on that domain (--domain) with the same DDS profile (--dds-profile, "
                   "e.g. deploy/dds/loopback.xml)?\n",
                   view.domain_id, options_.discovery_timeout_s);
      return 1;
    }
    return 0;
  }
  const bool terminal = !options_.json && isatty(fileno(out)) != 0;
  const auto period = std::chrono::duration<double>(1.0 / options_.refresh_hz);
  auto next = std::chrono::steady_clock::now();
  while (!service::stop_requested()) {
    const View view = snapshot();
    std::string frame;
    if (options_.json) {
      frame = render_json(view, monotonic_ns()) + "\n";
    } else if (terminal) {
      const TerminalSize size = terminal_size(out);  // every frame: follows a resize
      frame = terminal_frame(
          render(view, monotonic_ns(), std::max<std::size_t>(size.columns, 20) - 1), size.rows);
    } else {
      frame = render(view, monotonic_ns()) + "\n";
    }
    std::fputs(frame.c_str(), out);
    std::fflush(out);
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    service::sleep_until_stop_or(next);  // one wake-up per redraw, not one every 20 ms
  }
  return 0;
}

TerminalSize terminal_size(std::FILE* out) {
  TerminalSize size;
  winsize ws{};
  if (ioctl(fileno(out), TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0 && ws.ws_row > 0) {
    size.columns = ws.ws_col;
    size.rows = ws.ws_row;
    return size;
  }
  const auto from_env = [](const char* name, std::size_t fallback) {
    const char* value = std::getenv(name);
    char* end = nullptr;
    const long n = value != nullptr ? std::strtol(value, &end, 10) : 0;
    return n > 0 && end != nullptr && *end == '\0' ? static_cast<std::size_t>(n) : fallback;
  };
  size.columns = from_env("COLUMNS", size.columns);
  size.rows = from_env("LINES", size.rows);
  return size;
}

std::string terminal_frame(const std::string& text, std::size_t rows) {
  // Home, then each line erased to its end (a shorter text leaves nothing behind), then the
  // rest of the screen cleared. The last row stays empty: writing it would scroll.
  std::string frame = "\x1b[H";
  std::size_t row = 0;
  for (std::size_t start = 0; start < text.size() && row + 1 < rows; ++row) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    frame.append(text, start, end - start);
    frame += "\x1b[K\r\n";
    start = end + 1;
  }
  frame += "\x1b[J";
  return frame;
}

}  // namespace mrac::monitor
