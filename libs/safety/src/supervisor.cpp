#include "mrac/safety/supervisor.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "mrac/common/text.hpp"

namespace mrac::safety {
namespace {

constexpr auto drive_state_of(wire::DriveStateId id) { return static_cast<std::uint8_t>(id); }
constexpr std::uint8_t kOperationEnabled = drive_state_of(wire::DriveStateId::kOperationEnabled);
constexpr std::uint8_t kQuickStopActive = drive_state_of(wire::DriveStateId::kQuickStopActive);
constexpr std::uint8_t kFaultReactionActive =
    drive_state_of(wire::DriveStateId::kFaultReactionActive);
constexpr std::uint8_t kFault = drive_state_of(wire::DriveStateId::kFault);
constexpr std::uint8_t kUnknown = drive_state_of(wire::DriveStateId::kUnknown);

bool valid_joint(int joint_id) { return joint_id >= 1 && joint_id <= kJointCount; }

std::string joint_text(int joint_id, const std::string& what) {
  return "joint " + std::to_string(joint_id) + ": " + what;
}

// Limits and values in the verdict's text, to four significant digits.
std::string number(double v) { return number_text(v, 4); }

}  // namespace

Supervisor::Supervisor(const SupervisorConfig& config) : config_(config) {
  verdict_.text = "waiting for every process";
}

void Supervisor::on_joint_state(const JointStateInput& in, std::int64_t now_ns) {
  if (!valid_joint(in.joint_id)) {
    return;
  }
  Watch& w = watch_[static_cast<std::size_t>(in.joint_id - 1)];
  w.state_ns = now_ns;
  w.state_seq = std::max(w.state_seq, in.seq);
  cycle_ = std::max(cycle_, in.seq);
  last_state_ns_ = now_ns;
  if (!std::isfinite(in.position_rad) || !std::isfinite(in.velocity_rad_s) ||
      !std::isfinite(in.voltage_v)) {
    raise(Reason::kNonFinite, in.joint_id, joint_text(in.joint_id, "non-finite JointState"),
          now_ns);
    return;
  }
  if (in.drive_state == kUnknown) {
    w.enabled = false;
    if (w.drive_known) {
      raise(Reason::kBusFault, in.joint_id, joint_text(in.joint_id, "drive lost on the bus"),
            now_ns);
    }
    return;
  }
  w.drive_known = true;
  w.position_rad = in.position_rad;
  w.velocity_rad_s = in.velocity_rad_s;
  w.enabled = in.drive_state == kOperationEnabled;
  const auto& lim = config_.limits[static_cast<std::size_t>(in.joint_id - 1)];
  if (in.drive_state == kFault || in.drive_state == kFaultReactionActive) {
    if (!w.drive_fault) {
      w.drive_fault = true;
      raise(Reason::kDriveFault, in.joint_id, joint_text(in.joint_id, "drive in fault"), now_ns);
    }
    return;
  }
  // In RUNNING only the gateway's late-command policy quick-stops a drive (a controller missed
  // more than --max-late-cycles commands in a row, docs/safety.md). An outage shorter than the
  // silence timeout would otherwise leave that drive stopped under a RUNNING verdict.
  if (verdict_.state == SafetyStateId::kRunning && in.drive_state == kQuickStopActive) {
    raise(Reason::kControllerSilent, in.joint_id,
          joint_text(in.joint_id, "quick-stopped by the gateway (late commands)"), now_ns);
    return;
  }
  // Whatever the cause, a drive that leaves Operation enabled while RUNNING is a fault: the
  // following-error check of that joint cannot work any more.
  if (verdict_.state == SafetyStateId::kRunning) {
    if (w.enabled) {
      w.enabled_in_run = true;
    } else if (w.enabled_in_run && in.controller_lost) {
      // A short quick-stop ramp can end between two samples: Quick stop active never shows.
      raise(Reason::kControllerSilent, in.joint_id,
            joint_text(in.joint_id, "stopped by the gateway (late commands)"), now_ns);
      return;
    } else if (w.enabled_in_run) {
      raise(Reason::kDriveLeftOperation, in.joint_id,
            joint_text(in.joint_id, "drive left Operation enabled (state " +
                                        std::to_string(in.drive_state) + ")"),
            now_ns);
      return;
    }
  }
  if (in.position_rad < lim.min_position_rad || in.position_rad > lim.max_position_rad) {
    raise(Reason::kPositionLimit, in.joint_id,
          joint_text(in.joint_id, "position " + number(in.position_rad) + " rad outside [" +
                                      number(lim.min_position_rad) + ", " +
                                      number(lim.max_position_rad) + "]"),
          now_ns);
    return;
  }
  if (std::abs(in.velocity_rad_s) > lim.max_velocity_rad_s) {
    raise(Reason::kVelocityLimit, in.joint_id,
          joint_text(in.joint_id, "velocity " + number(in.velocity_rad_s) + " rad/s over " +
                                      number(lim.max_velocity_rad_s)),
          now_ns);
    return;
  }
  // Per joint: one disabled drive never pauses the check of the others.
  if (verdict_.state == SafetyStateId::kRunning && w.enabled && w.have_setpoint) {
    const double error = in.position_rad - w.setpoint_rad;
    if (std::abs(error) > config_.max_following_error_rad) {
      raise(Reason::kFollowingError, in.joint_id,
            joint_text(in.joint_id, "following error " + number(error) + " rad over " +
                                        number(config_.max_following_error_rad)),
            now_ns);
    }
  }
}

void Supervisor::on_setpoint(int joint_id, double position_rad, double velocity_rad_s,
                             double acceleration_rad_s2, std::int64_t now_ns, std::uint64_t seq) {
  if (!valid_joint(joint_id)) {
    return;
  }
  Watch& w = watch_[static_cast<std::size_t>(joint_id - 1)];
  if (!std::isfinite(position_rad) || !std::isfinite(velocity_rad_s) ||
      !std::isfinite(acceleration_rad_s2)) {
    raise(Reason::kNonFinite, joint_id, joint_text(joint_id, "non-finite JointSetpoint"), now_ns);
    return;
  }
  w.setpoint_ns = now_ns;
  w.setpoint_seq = std::max(w.setpoint_seq, seq);
  w.setpoint_rad = position_rad;
  w.have_setpoint = true;
}

void Supervisor::on_command(int joint_id, double voltage_v, bool saturated, std::int64_t now_ns,
                            std::uint64_t seq) {
  if (!valid_joint(joint_id)) {
    return;
  }
  Watch& w = watch_[static_cast<std::size_t>(joint_id - 1)];
  if (!std::isfinite(voltage_v)) {
    raise(Reason::kNonFinite, joint_id, joint_text(joint_id, "non-finite JointCommand"), now_ns);
    return;
  }
  w.command_ns = now_ns;
  w.command_seq = std::max(w.command_seq, seq);
  if (saturated && w.enabled) {
    if (w.saturated_since_ns < 0) {
      w.saturated_since_ns = now_ns;
    }
  } else {
    w.saturated_since_ns = -1;
  }
}

void Supervisor::on_drive_fault(int joint_id, std::uint16_t emcy_code, std::int64_t now_ns) {
  std::ostringstream text;
  text << "EMCY 0x" << std::hex << emcy_code;
  raise(Reason::kDriveFault, joint_id, joint_text(joint_id, text.str()), now_ns);
}

void Supervisor::on_gateway_latch(const GatewayLatch& latch, std::int64_t now_ns) {
  const bool first = !gateway_reported_;
  gateway_reported_ = true;
  // A report sent before the gateway saw the last reset still carries the old fault.
  const bool settling = reset_at_ns_ >= 0 && now_ns - reset_at_ns_ < config_.gateway_latch_grace_ns;
  if (latch.fault != Reason::kNone && !settling) {
    raise(latch.fault, latch.joint,
          "gateway: " + (latch.joint == 0 ? std::string(to_string(latch.fault))
                                          : joint_text(latch.joint, to_string(latch.fault))),
          now_ns);
    return;
  }
  if (first && latch.latched &&
      (verdict_.state == SafetyStateId::kInit || verdict_.state == SafetyStateId::kReady)) {
    enter(SafetyStateId::kStopped, config_.fault_category, Reason::kSupervisorRestarted, 0,
          "supervisor restarted while the gateway held a stop: reset to run", now_ns);
    return;
  }
  if (!latch.latched || verdict_.state != SafetyStateId::kRunning) {
    gateway_latched_since_ns_ = -1;
    return;
  }
  if (gateway_latched_since_ns_ < 0) {
    gateway_latched_since_ns_ = std::max(now_ns, entered_ns_);
  }
  if (now_ns - gateway_latched_since_ns_ > config_.gateway_latch_grace_ns) {
    raise(Reason::kGatewayStopped, 0, "gateway holds its stop while RUNNING (no reset seen)",
          now_ns);
  }
}

void Supervisor::request_stop(StopCategory category, std::int64_t now_ns) {
  if (verdict_.state == SafetyStateId::kFault || verdict_.state == SafetyStateId::kStopped) {
    return;
  }
  enter(SafetyStateId::kStopping, category, Reason::kStopRequested, 0, "stop requested", now_ns);
}

void Supervisor::request_reset(std::int64_t now_ns) {
  if (verdict_.state != SafetyStateId::kFault && verdict_.state != SafetyStateId::kStopped) {
    return;
  }
  for (auto& w : watch_) {
    w.drive_fault = false;
    w.saturated_since_ns = -1;
  }
  reset_at_ns_ = now_ns;
  enter(SafetyStateId::kReady, StopCategory::kNone, Reason::kNone, 0, "reset", now_ns);
}

void Supervisor::tick(std::int64_t now_ns) {
  Reason why = Reason::kNone;
  int joint = 0;
  switch (verdict_.state) {
    case SafetyStateId::kInit:
      if (all_alive(now_ns, &why, &joint)) {
        enter(SafetyStateId::kReady, StopCategory::kNone, Reason::kNone, 0, "every process alive",
              now_ns);
      }
      break;
    case SafetyStateId::kReady:
      if (!all_alive(now_ns, &why, &joint)) {
        enter(SafetyStateId::kInit, StopCategory::kNone, why, joint, "waiting for every process",
              now_ns);
      } else if (config_.auto_run) {
        enter(SafetyStateId::kRunning, StopCategory::kNone, Reason::kNone, 0, "running", now_ns);
      }
      break;
    case SafetyStateId::kRunning:
      if (!all_alive(now_ns, &why, &joint)) {
        raise(why, joint, joint == 0 ? to_string(why) : joint_text(joint, to_string(why)), now_ns);
        break;
      }
      for (int j = 1; j <= kJointCount; ++j) {
        const Watch& w = watch_[static_cast<std::size_t>(j - 1)];
        if (w.saturated_since_ns >= 0 &&
            now_ns - w.saturated_since_ns > config_.saturation_timeout_ns) {
          raise(Reason::kSaturation, j, joint_text(j, to_string(Reason::kSaturation)), now_ns);
          break;
        }
      }
      break;
    case SafetyStateId::kStopping:
      if (!any_enabled() || now_ns - entered_ns_ > config_.stop_timeout_ns) {
        enter(SafetyStateId::kStopped, verdict_.category, verdict_.reason, verdict_.offending_joint,
              verdict_.text, now_ns);
      }
      break;
    case SafetyStateId::kStopped:
    case SafetyStateId::kFault:
      break;
  }
}

void Supervisor::raise(Reason reason, int joint_id, const std::string& text, std::int64_t now_ns) {
  if (verdict_.state == SafetyStateId::kFault) {
    return;  // latched: the first cause stays
  }
  if (verdict_.state == SafetyStateId::kInit || verdict_.state == SafetyStateId::kReady) {
    if (reason == Reason::kGatewaySilent || reason == Reason::kControllerSilent ||
        reason == Reason::kPlannerSilent) {
      return;  // not everyone is up yet: that is what INIT waits for
    }
  }
  enter(SafetyStateId::kFault, config_.fault_category, reason, joint_id, text, now_ns);
}

void Supervisor::enter(SafetyStateId state, StopCategory category, Reason reason, int joint,
                       std::string text, std::int64_t now_ns) {
  verdict_.state = state;
  verdict_.category = category;
  verdict_.reason = reason;
  verdict_.offending_joint = joint;
  verdict_.text = std::move(text);
  entered_ns_ = now_ns;
  ++changes_;
  if (state == SafetyStateId::kRunning) {
    for (auto& w : watch_) {
      w.enabled_in_run = false;
    }
    gateway_latched_since_ns_ = -1;
  }
}

bool Supervisor::silent_in_lockstep(std::int64_t t_ns, std::uint64_t seq,
                                    std::int64_t now_ns) const {
  if (t_ns < 0) {
    return true;
  }
  if (cycle_ > seq && cycle_ - seq > config_.silence_cycles) {
    return true;  // the gateway cycled on without it
  }
  // Behind and quiet: the cycle waits for this writer, and it has not answered for long.
  return seq < cycle_ && now_ns - t_ns > config_.lockstep_backstop_ns;
}

bool Supervisor::all_alive(std::int64_t now_ns, Reason* why, int* joint) const {
  // Real time: silent after the wall-clock timeout. Lock-step: by cycles, with a wall-clock
  // backstop (silent_in_lockstep).
  const auto silent = [&](std::int64_t t, std::uint64_t seq) {
    if (config_.lockstep) {
      return silent_in_lockstep(t, seq, now_ns);
    }
    return t < 0 || now_ns - t > config_.silence_timeout_ns;
  };
  int silent_states = 0;
  for (const auto& w : watch_) {
    silent_states += silent(w.state_ns, w.state_seq) ? 1 : 0;
  }
  // Lock-step: the gateway sets the cycle, and re-sends a waiting cycle's JointState of every
  // joint whose command is missing; a live gateway is never quiet for long.
  if (config_.lockstep && now_ns - last_state_ns_ > config_.lockstep_backstop_ns) {
    ++silent_states;
  }
  if (silent_states > 0) {
    *why = Reason::kGatewaySilent;
    *joint = 0;
    return false;
  }
  for (int j = 1; j <= kJointCount; ++j) {
    const Watch& w = watch_[static_cast<std::size_t>(j - 1)];
    if (silent(w.command_ns, w.command_seq)) {
      *why = Reason::kControllerSilent;
      *joint = j;
      return false;
    }
  }
  for (const auto& w : watch_) {
    if (silent(w.setpoint_ns, w.setpoint_seq)) {
      *why = Reason::kPlannerSilent;
      *joint = 0;
      return false;
    }
  }
  return true;
}

bool Supervisor::any_enabled() const {
  for (const auto& w : watch_) {
    if (w.enabled) {
      return true;
    }
  }
  return false;
}

}  // namespace mrac::safety
