#include "mrac/gateway/safety_gate.hpp"

namespace mrac::gateway {

using safety::Reason;
using safety::SafetyStateId;
using safety::StopCategory;

Mode SafetyGate::stop_mode(StopCategory category) noexcept {
  switch (category) {
    case StopCategory::kCat0:
      return Mode::kStopCat0;
    case StopCategory::kCat2:
      return Mode::kStopCat2;
    default:
      return Mode::kStopCat1;
  }
}

void SafetyGate::raise(Reason reason, int joint) noexcept {
  if (fault_ == Reason::kNone) {
    fault_ = reason;
    fault_joint_ = joint;
  }
  if (!latched_ || latched_mode_ == Mode::kStopCat2) {
    latched_mode_ = Mode::kStopCat1;  // a fault never keeps the drives powered and holding
  }
  latched_ = true;
  reset_pending_ = false;
}

bool SafetyGate::reset_armed(std::int64_t now_ns) const noexcept {
  return reset_pending_ && now_ns - reset_at_ns_ <= config_.reset_window_ns;
}

Mode SafetyGate::step(const SafetyInput& in, std::int64_t now_ns) noexcept {
  if (in.foreign_samples > foreign_seen_) {
    foreign_seen_ = in.foreign_samples;
    raise(Reason::kForeignSafetyWriter, 0);
  }
  if (in.reset_id != 0 && in.reset_id != reset_handled_) {
    reset_handled_ = in.reset_id;
    reset_at_ns_ = in.reset_received_ns;
    reset_pending_ = true;
    fault_ = Reason::kNone;  // a condition that persists raises it again
    fault_joint_ = 0;
  }
  if (in.received_ns == 0) {
    return latched_ ? latched_mode_ : Mode::kHold;
  }
  if (now_ns - in.received_ns > config_.safety_timeout_ns) {
    latched_ = true;
    latched_mode_ = Mode::kNoSafety;
    return Mode::kNoSafety;
  }
  if (fault_ != Reason::kNone) {
    return latched_mode_;
  }
  switch (in.state) {
    case SafetyStateId::kRunning:
      if (latched_ && reset_armed(now_ns) && in.received_ns >= reset_at_ns_) {
        latched_ = false;
        reset_pending_ = false;
      }
      return latched_ ? latched_mode_ : Mode::kRun;
    case SafetyStateId::kStopping:
    case SafetyStateId::kStopped:
    case SafetyStateId::kFault: {
      const Mode mode = stop_mode(in.category);
      if (!latched_ || latched_mode_ != Mode::kNoSafety || mode == Mode::kStopCat0) {
        latched_mode_ = mode;
      }
      latched_ = true;
      return latched_mode_;
    }
    case SafetyStateId::kInit:
    case SafetyStateId::kReady:
      break;
  }
  return Mode::kHold;  // INIT, READY: drives stay disabled, latched or not
}

}  // namespace mrac::gateway
