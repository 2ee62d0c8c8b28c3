#include "view.hpp"

#include <cstdarg>
#include <cstdio>

#include "mrac/common/units.hpp"

namespace mrac::monitor {
namespace {

constexpr std::int64_t kStaleAfter_ns = 1'000'000'000;

[[gnu::format(printf, 2, 3)]] void append(std::string& out, const char* format, ...) {
  char buffer[512];
  va_list args;
  va_start(args, format);
  const int n = std::vsnprintf(buffer, sizeof buffer, format, args);
  va_end(args);
  if (n > 0) {
    out.append(buffer, static_cast<std::size_t>(std::min(n, static_cast<int>(sizeof buffer) - 1)));
  }
}

double ms(std::int64_t ns) { return static_cast<double>(ns) / 1e6; }

void append_age(std::string& out, std::int64_t received_ns, std::int64_t now_ns) {
  if (now_ns - received_ns > kStaleAfter_ns) {
    append(out, "  (stale %.1f s)", static_cast<double>(now_ns - received_ns) / 1e9);
  }
}

void render_joint(std::string& out, std::size_t index, const JointView& j, std::int64_t now_ns) {
  append(out, "joint %zu", index + 1);
  if (!j.has_state && !j.has_setpoint && !j.has_command && !j.has_status) {
    out += "  no data\n";
    return;
  }
  if (j.has_state) {
    append(out, "  theta %9.3f deg", deg_from_rad(j.state.position_rad()));
  } else {
    out += "  theta       -    ";
  }
  if (j.has_setpoint) {
    append(out, "  theta_d %9.3f deg", deg_from_rad(j.setpoint.position_rad()));
  } else {
    out += "  theta_d       -    ";
  }
  if (j.has_state && j.has_setpoint) {
    append(out, "  error %8.3f deg",
           deg_from_rad(j.state.position_rad() - j.setpoint.position_rad()));
  } else if (j.has_status) {
    append(out, "  error %8.3f deg", deg_from_rad(j.status.tracking_error_rad()));
  }
  if (j.has_command) {
    append(out, "  u %+7.3f V  law %s", j.command.voltage_v(),
           law_name(j.command.law_id()).c_str());
  }
  if (j.latency.count > 0) {
    append(out, "  latency %.3f ms (mean %.3f, max %.3f)", ms(j.latency.last_ns),
           ms(j.latency.sum_ns / static_cast<std::int64_t>(j.latency.count)), ms(j.latency.max_ns));
  }
  if (j.has_state) {
    append(out, "  drive %s", drive_state_name(j.state.drive_state()).c_str());
    append_age(out, j.state_received_ns, now_ns);
  }
  out += '\n';
  if (j.has_status) {
    const auto& s = j.status;
    append(out,
           "    k1 %.5g  k2 %.5g  phi %.5g  disturbance %.4g V  step %.1f us (max %.1f)"
           "  deadline misses %llu (raw %llu)  rejected states %llu setpoints %llu"
           "  held setpoints %llu\n",
           s.k1(), s.k2(), s.phi(), s.disturbance_estimate_v(),
           static_cast<double>(s.step_time_ns()) / 1e3,
           static_cast<double>(s.step_time_max_ns()) / 1e3,
           static_cast<unsigned long long>(s.deadline_missed_events()),
           static_cast<unsigned long long>(s.deadline_missed_raw()),
           static_cast<unsigned long long>(s.rejected_states()),
           static_cast<unsigned long long>(s.rejected_setpoints()),
           static_cast<unsigned long long>(s.missing_setpoints()));
  }
}

void render_gateway(std::string& out, const View& view, std::int64_t now_ns) {
  if (!view.has_gateway) {
    out += "gateway: no data\n";
    return;
  }
  const auto& g = view.gateway;
  append(out,
         "gateway: seq %llu  cycles %llu  missed %llu  cycle max %.1f us  jitter max %.1f us"
         "  frames tx %llu rx %llu  malformed %llu  invalid %llu  unknown %llu%s",
         static_cast<unsigned long long>(g.seq()), static_cast<unsigned long long>(g.cycles()),
         static_cast<unsigned long long>(g.missed_cycles()),
         static_cast<double>(g.cycle_time_max_ns()) / 1e3,
         static_cast<double>(g.jitter_max_ns()) / 1e3,
         static_cast<unsigned long long>(g.frames_sent()),
         static_cast<unsigned long long>(g.frames_received()),
         static_cast<unsigned long long>(g.malformed_datagrams()),
         static_cast<unsigned long long>(g.invalid_frames()),
         static_cast<unsigned long long>(g.unknown_frames()),
         g.stopping() != 0 ? "  STOPPING" : "");
  append_age(out, view.gateway_received_ns, now_ns);
  out += '\n';
  for (const auto& d : g.drives()) {
    append(out,
           "  drive %u: %s  statusword 0x%04x  emcy 0x%04x  heartbeat age %s  tpdo gaps %llu"
           "  late commands %llu  substituted %llu  rejected commands %llu\n",
           d.joint_id(), drive_state_name(d.drive_state()).c_str(), d.statusword(),
           d.last_emcy_code(),
           d.heartbeat_age_ns() < 0
               ? "never"
               : (std::to_string(d.heartbeat_age_ns() / 1'000'000) + " ms").c_str(),
           static_cast<unsigned long long>(d.tpdo_gaps()),
           static_cast<unsigned long long>(d.late_commands()),
           static_cast<unsigned long long>(d.substituted_commands()),
           static_cast<unsigned long long>(d.rejected_commands()));
  }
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

std::string safety_state_name(std::uint8_t state) {
  static constexpr const char* kNames[] = {"INIT",     "READY",   "RUNNING",
                                           "STOPPING", "STOPPED", "FAULT"};
  if (state < std::size(kNames)) {
    return kNames[state];
  }
  return "UNKNOWN(" + std::to_string(state) + ")";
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

std::string render(const View& view, std::int64_t now_ns) {
  std::string out;
  append(out, "mrac-monitor  domain %u\n", view.domain_id);
  for (std::size_t i = 0; i < view.joints.size(); ++i) {
    render_joint(out, i, view.joints[i], now_ns);
  }
  if (!view.has_safety) {
    out += "safety: UNKNOWN\n";
  } else {
    const auto& s = view.safety;
    out += "safety: " + safety_state_name(s.state()) + "\n";
    append(out, "  stop category %s  offending joint %s  reason %u%s%s  counter %llu",
           s.stop_category() == static_cast<std::uint8_t>(wire::StopCategory::kNone)
               ? "none"
               : std::to_string(s.stop_category()).c_str(),
           s.offending_joint() == 0 ? "none" : std::to_string(s.offending_joint()).c_str(),
           s.reason_code(), s.reason_text().c_str()[0] != '\0' ? ": " : "", s.reason_text().c_str(),
           static_cast<unsigned long long>(s.counter()));
    append_age(out, view.safety_received_ns, now_ns);
    out += '\n';
  }
  render_gateway(out, view, now_ns);
  return out;
}

}  // namespace mrac::monitor
