#include "view.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <vector>

#include "mrac/common/text.hpp"
#include "mrac/common/units.hpp"

namespace mrac::monitor {
namespace {

constexpr std::int64_t kStaleAfter_ns = 1'000'000'000;

[[gnu::format(printf, 1, 2)]] std::string format(const char* fmt, ...) {
  char buffer[512];
  va_list args;
  va_start(args, fmt);
  const int n = std::vsnprintf(buffer, sizeof buffer, fmt, args);
  va_end(args);
  if (n <= 0) {
    return {};
  }
  return {buffer, static_cast<std::size_t>(std::min(n, static_cast<int>(sizeof buffer) - 1))};
}

double ms(std::int64_t ns) { return static_cast<double>(ns) / 1e6; }

/// One output line: a head that is always shown, then columns in display order, each with a
/// rank (0 most important). When the line is wider than the limit, the columns of the
/// highest rank go first; rank 0 is never dropped, the line is cut instead. Never wraps.
class Line {
 public:
  Line(std::string& out, std::size_t columns) : out_(out), columns_(columns) {}
  Line(const Line&) = delete;
  Line& operator=(const Line&) = delete;
  ~Line() { end(); }

  Line& head(std::string text) {
    head_ = std::move(text);
    return *this;
  }
  /// `text` carries its own separator ("  theta ...").
  Line& column(std::string text, int rank) {
    columns_text_.push_back({std::move(text), rank});
    return *this;
  }

 private:
  struct Column {
    std::string text;
    int rank;
  };

  std::size_t width() const {
    std::size_t n = head_.size();
    for (const auto& c : columns_text_) {
      n += c.text.size();
    }
    return n;
  }

  void end() {
    while (columns_ > 0 && width() > columns_) {
      auto least = columns_text_.end();  // the last of the least important rank above 0
      for (auto it = columns_text_.begin(); it != columns_text_.end(); ++it) {
        if (it->rank > 0 && (least == columns_text_.end() || it->rank >= least->rank)) {
          least = it;
        }
      }
      if (least == columns_text_.end()) {
        break;  // rank 0 only: cut at the width below
      }
      columns_text_.erase(least);
    }
    std::string line = head_;
    for (const auto& c : columns_text_) {
      line += c.text;
    }
    if (columns_ > 0 && line.size() > columns_) {
      line.resize(columns_);
    }
    out_ += line;
    out_ += '\n';
  }

  std::string& out_;
  std::size_t columns_;
  std::string head_;
  std::vector<Column> columns_text_;
};

// "  restarted 2x, 14 s ago" once a new writer was seen; "" before.
std::string restarts(const char* who, const Restarts& r, std::int64_t now_ns) {
  if (r.count == 0) {
    return {};
  }
  return format("  %s%srestarted %ux, %.0f s ago", who, who[0] != '\0' ? " " : "", r.count,
                static_cast<double>(now_ns - r.last_ns) / 1e9);
}

std::string age(std::int64_t received_ns, std::int64_t now_ns) {
  if (now_ns - received_ns > kStaleAfter_ns) {
    return format("  (stale %.1f s)", static_cast<double>(now_ns - received_ns) / 1e9);
  }
  return {};
}

unsigned long long ull(std::uint64_t v) { return static_cast<unsigned long long>(v); }

void render_joint(std::string& out, std::size_t columns, std::size_t index, const JointView& j,
                  std::int64_t now_ns) {
  {
    Line line(out, columns);
    line.head(format("joint %zu", index + 1));
    if (!j.has_state && !j.has_setpoint && !j.has_command && !j.has_status) {
      line.column("  no data", 0);
      return;
    }
    line.column(j.has_state ? format("  theta %9.3f deg", deg_from_rad(j.state.position_rad()))
                            : std::string("  theta       -    "),
                0);
    line.column(j.has_setpoint
                    ? format("  theta_d %9.3f deg", deg_from_rad(j.setpoint.position_rad()))
                    : std::string("  theta_d       -    "),
                0);
    if (j.has_state && j.has_setpoint) {
      line.column(format("  error %8.3f deg",
                         deg_from_rad(j.state.position_rad() - j.setpoint.position_rad())),
                  1);
    } else if (j.has_status) {
      line.column(format("  error %8.3f deg", deg_from_rad(j.status.tracking_error_rad())), 1);
    }
    if (j.has_command) {
      line.column(format("  u %+7.3f V", j.command.voltage_v()), 3);
      line.column("  law " + law_name(j.command.law_id()), 4);
    }
    if (j.latency.count > 0) {
      line.column(format("  latency %.3f ms", ms(j.latency.last_ns)), 5);
      line.column(format(" (mean %.3f, max %.3f)",
                         ms(j.latency.sum_ns / static_cast<std::int64_t>(j.latency.count)),
                         ms(j.latency.max_ns)),
                  7);
    }
    if (j.has_state) {
      line.column("  drive " + drive_state_name(j.state.drive_state()), 2);
      line.column(age(j.state_received_ns, now_ns), 0);
    }
    line.column(restarts("controller", j.controller, now_ns), 0);
    const bool standby_alive = j.standby_seen_ns != 0 && now_ns - j.standby_seen_ns < 1'000'000'000;
    line.column(standby_alive ? "  standby ready" : "", 1);
  }
  if (j.has_status) {
    const auto& s = j.status;
    Line line(out, columns);
    line.head("   ");
    line.column(format(" k1 %.5g", s.k1()), 0);
    line.column(format("  k2 %.5g", s.k2()), 0);
    line.column(format("  phi %.5g", s.phi()), 0);
    line.column(format("  disturbance %.4g V", s.disturbance_estimate_v()), 2);
    line.column(format("  step %.1f us", static_cast<double>(s.step_time_ns()) / 1e3), 4);
    line.column(format(" (max %.1f)", static_cast<double>(s.step_time_max_ns()) / 1e3), 6);
    line.column(format("  deadline misses %llu", ull(s.deadline_missed_events())), 1);
    line.column(format(" (raw %llu)", ull(s.deadline_missed_raw())), 6);
    line.column(format("  rejected states %llu setpoints %llu", ull(s.rejected_states()),
                       ull(s.rejected_setpoints())),
                3);
    line.column(format("  held setpoints %llu", ull(s.missing_setpoints())), 3);
  }
}

void render_gateway(std::string& out, std::size_t columns, const View& view, std::int64_t now_ns) {
  if (!view.has_gateway) {
    Line(out, columns).head("gateway: no data");
    return;
  }
  const auto& g = view.gateway;
  {
    Line line(out, columns);
    line.head(format("gateway: seq %llu", ull(g.seq())));
    line.column(format("  cycles %llu", ull(g.cycles())), 2);
    line.column(format("  missed %llu", ull(g.missed_cycles())), 1);
    line.column(format("  cycle max %.1f us", static_cast<double>(g.cycle_time_max_ns()) / 1e3), 3);
    line.column(format("  jitter max %.1f us", static_cast<double>(g.jitter_max_ns()) / 1e3), 3);
    line.column(format("  frames tx %llu rx %llu", ull(g.frames_sent()), ull(g.frames_received())),
                4);
    line.column(format("  malformed %llu", ull(g.malformed_datagrams())), 5);
    line.column(format("  invalid %llu", ull(g.invalid_frames())), 5);
    line.column(format("  unknown %llu", ull(g.unknown_frames())), 5);
    line.column(g.stopping() != 0 ? "  STOPPING" : "", 0);
    line.column(age(view.gateway_received_ns, now_ns), 0);
    line.column(restarts("", view.gateway_process, now_ns), 0);
  }
  for (const auto& d : g.drives()) {
    Line line(out, columns);
    line.head(format("  drive %u: %s", d.joint_id(), drive_state_name(d.drive_state()).c_str()));
    line.column(format("  statusword 0x%04x", d.statusword()), 1);
    line.column(format("  emcy 0x%04x", d.last_emcy_code()), 0);
    line.column(
        "  heartbeat age " + (d.heartbeat_age_ns() < 0
                                  ? std::string("never")
                                  : std::to_string(d.heartbeat_age_ns() / 1'000'000) + " ms"),
        2);
    line.column(format("  tpdo gaps %llu", ull(d.tpdo_gaps())), 3);
    line.column(format("  late commands %llu", ull(d.late_commands())), 3);
    line.column(format("  substituted %llu", ull(d.substituted_commands())), 4);
    line.column(format("  rejected commands %llu", ull(d.rejected_commands())), 4);
    if (d.controller_switches() > 0 || d.active_controller() == 2) {
      line.column(
          format("  commands from %s, %llu switches",
                 d.active_controller() == 2 ? "BACKUP" : "primary", ull(d.controller_switches())),
          1);
    }
  }
}

void render_safety(std::string& out, std::size_t columns, const View& view, std::int64_t now_ns) {
  if (!view.has_safety) {
    Line(out, columns).head("safety: UNKNOWN");
    return;
  }
  const auto& s = view.safety;
  {
    Line line(out, columns);
    line.head("safety: " + safety_state_name(s.state()));
    line.column(safety_remedy(s), 0);
    line.column(age(view.safety_received_ns, now_ns), 0);
    line.column(restarts("supervisor", view.supervisor, now_ns), 0);
    line.column(restarts("planner", view.planner, now_ns), 1);
  }
  Line line(out, columns);
  line.head(format("  stop category %s",
                   s.stop_category() == static_cast<std::uint8_t>(wire::StopCategory::kNone)
                       ? "none"
                       : std::to_string(s.stop_category()).c_str()));
  line.column("  offending joint " +
                  (s.offending_joint() == 0 ? "none" : std::to_string(s.offending_joint())),
              0);
  line.column(format("  reason %u%s%s", s.reason_code(),
                     s.reason_text().c_str()[0] != '\0' ? ": " : "", s.reason_text().c_str()),
              0);
  line.column(format("  counter %llu", ull(s.counter())), 1);
}

}  // namespace

bool View::complete() const {
  for (const auto& j : joints) {
    if (!j.has_state || !j.has_setpoint || !j.has_command || !j.has_status) {
      return false;
    }
  }
  return has_safety && has_gateway;
}

bool View::empty() const {
  for (const auto& j : joints) {
    if (j.has_state || j.has_setpoint || j.has_command || j.has_status) {
      return false;
    }
  }
  return !has_safety && !has_gateway;
}

std::string safety_state_name(std::uint8_t state) {
  static constexpr const char* kNames[] = {"INIT",     "READY",   "RUNNING",
                                           "STOPPING", "STOPPED", "FAULT"};
  if (state < std::size(kNames)) {
    return kNames[state];
  }
  return "UNKNOWN(" + std::to_string(state) + ")";
}

std::string safety_remedy(const msg::SafetyState& s) {
  using wire::SafetyStateId;
  const std::string joint =
      s.offending_joint() == 0 ? "" : "joint " + std::to_string(s.offending_joint()) + ": ";
  const std::string reason = s.reason_text().c_str()[0] == '\0'
                                 ? "reason " + std::to_string(s.reason_code())
                                 : std::string(s.reason_text().c_str());
  switch (static_cast<SafetyStateId>(s.state())) {
    case SafetyStateId::kFault:
      return " latched (" + joint + reason + ") -> mrac-move --reset";
    case SafetyStateId::kStopped:
      return " latched -> mrac-move --reset";
    case SafetyStateId::kStopping:
      return " (braking; then STOPPED, latched)";
    default:
      return {};
  }
}

std::string drive_state_name(std::uint8_t state) {
  static constexpr const char* kNames[] = {"not-ready",      "disabled", "ready",
                                           "switched-on",    "enabled",  "quick-stop",
                                           "fault-reaction", "fault"};
  if (state < std::size(kNames)) {
    return kNames[state];
  }
  return state == static_cast<std::uint8_t>(wire::DriveStateId::kUnknown)
             ? "unknown"
             : "state-" + std::to_string(state);
}

std::string law_name(std::uint8_t law_id) {
  static constexpr const char* kNames[] = {"pid", "tde_ntsm", "mrac", "mrac_dr"};
  return law_id < std::size(kNames) ? kNames[law_id] : "law-" + std::to_string(law_id);
}

std::string render(const View& view, std::int64_t now_ns, std::size_t columns) {
  std::string out;
  Line(out, columns).head(format("mrac-monitor  domain %u", view.domain_id));
  for (std::size_t i = 0; i < view.joints.size(); ++i) {
    render_joint(out, columns, i, view.joints[i], now_ns);
  }
  render_safety(out, columns, view, now_ns);
  render_gateway(out, columns, view, now_ns);
  return out;
}

namespace {

// Nine significant digits: enough for every field, short enough to read.
constexpr int kJsonDigits = 9;

std::string json_age(std::int64_t received_ns, std::int64_t now_ns) {
  return json_number(static_cast<double>(now_ns - received_ns) / 1e9, kJsonDigits);
}

}  // namespace

std::string render_json(const View& view, std::int64_t now_ns) {
  std::string out = format("{\"domain\":%u,\"planner_restarts\":%u,\"safety\":", view.domain_id,
                           view.planner.count);
  if (view.has_safety) {
    const auto& s = view.safety;
    out += format("{\"state\":%u,\"name\":", s.state()) + json_string(safety_state_name(s.state()));
    out += format(",\"stop_category\":%u,\"offending_joint\":%u,\"reason_code\":%u,\"reason\":",
                  s.stop_category(), s.offending_joint(), s.reason_code());
    out += json_string(s.reason_text().c_str()) + ",\"remedy\":" + json_string(safety_remedy(s));
    out += format(",\"counter\":%llu,\"supervisor_restarts\":%u,\"age_s\":", ull(s.counter()),
                  view.supervisor.count) +
           json_age(view.safety_received_ns, now_ns) + "}";
  } else {
    out += "null";
  }
  out += ",\"joints\":[";
  for (std::size_t i = 0; i < view.joints.size(); ++i) {
    const JointView& j = view.joints[i];
    out += format("%s{\"joint\":%zu,\"state\":", i == 0 ? "" : ",", i + 1);
    if (j.has_state) {
      out += "{\"position_deg\":" + json_number(deg_from_rad(j.state.position_rad()), kJsonDigits) +
             ",\"velocity_deg_s\":" +
             json_number(deg_from_rad(j.state.velocity_rad_s()), kJsonDigits) +
             ",\"drive\":" + json_string(drive_state_name(j.state.drive_state())) +
             format(",\"seq\":%llu,\"age_s\":", ull(j.state.seq())) +
             json_age(j.state_received_ns, now_ns) + "}";
    } else {
      out += "null";
    }
    out += ",\"setpoint\":";
    out += j.has_setpoint ? "{\"position_deg\":" +
                                json_number(deg_from_rad(j.setpoint.position_rad()), kJsonDigits) +
                                format(",\"mode\":%u}", j.setpoint.mode())
                          : std::string("null");
    out += ",\"command\":";
    out += j.has_command ? "{\"voltage_v\":" + json_number(j.command.voltage_v(), kJsonDigits) +
                               ",\"law\":" + json_string(law_name(j.command.law_id())) + "}"
                         : std::string("null");
    out += ",\"status\":";
    if (j.has_status) {
      const auto& s = j.status;
      out += "{\"k1\":" + json_number(s.k1(), kJsonDigits) +
             ",\"k2\":" + json_number(s.k2(), kJsonDigits) +
             ",\"phi\":" + json_number(s.phi(), kJsonDigits) +
             ",\"disturbance_v\":" + json_number(s.disturbance_estimate_v(), kJsonDigits) +
             ",\"tracking_error_deg\":" +
             json_number(deg_from_rad(s.tracking_error_rad()), kJsonDigits) +
             format(
                 ",\"deadline_misses\":%llu,\"rejected_states\":%llu,"
                 "\"rejected_setpoints\":%llu,\"held_setpoints\":%llu}",
                 ull(s.deadline_missed_events()), ull(s.rejected_states()),
                 ull(s.rejected_setpoints()), ull(s.missing_setpoints()));
    } else {
      out += "null";
    }
    out += j.latency.count > 0
               ? ",\"latency_ms\":{\"last\":" + json_number(ms(j.latency.last_ns), kJsonDigits) +
                     ",\"mean\":" +
                     json_number(ms(j.latency.sum_ns / static_cast<std::int64_t>(j.latency.count)),
                                 kJsonDigits) +
                     ",\"max\":" + json_number(ms(j.latency.max_ns), kJsonDigits) + "}"
               : std::string(",\"latency_ms\":null");
    out += format(",\"controller_restarts\":%u}", j.controller.count);
  }
  out += "],\"gateway\":";
  if (view.has_gateway) {
    const auto& g = view.gateway;
    out += format(
        "{\"seq\":%llu,\"cycles\":%llu,\"missed\":%llu,\"stopping\":%s,\"restarts\":%u,"
        "\"drives\":[",
        ull(g.seq()), ull(g.cycles()), ull(g.missed_cycles()), g.stopping() != 0 ? "true" : "false",
        view.gateway_process.count);
    bool first = true;
    for (const auto& d : g.drives()) {
      out += format("%s{\"joint\":%u,\"state\":", first ? "" : ",", d.joint_id()) +
             json_string(drive_state_name(d.drive_state())) +
             format(",\"statusword\":%u,\"emcy\":%u}", d.statusword(), d.last_emcy_code());
      first = false;
    }
    out += "],\"age_s\":" + json_age(view.gateway_received_ns, now_ns) + "}";
  } else {
    out += "null";
  }
  return out + "}";
}

}  // namespace mrac::monitor
