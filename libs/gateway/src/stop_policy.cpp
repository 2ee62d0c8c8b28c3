#include "mrac/gateway/stop_policy.hpp"

#include <cmath>

namespace mrac::gateway {

using drive::DriveRequest;
using drive::DriveState;

bool StopPolicy::all_still(const CycleInput& in, double still_rad_s) noexcept {
  for (const auto& j : in.joints) {
    if (std::abs(j.velocity_rad_s) > still_rad_s) {
      return false;
    }
  }
  return true;
}

void StopPolicy::enter(Mode mode, std::int64_t now_ns) noexcept {
  if (mode == Mode::kStopCat1 || mode == Mode::kStopCat2 || mode == Mode::kStopCat0 ||
      mode == Mode::kNoSafety) {
    stop_started_ns_ = now_ns;
    stop_done_ = false;
  }
  if (mode == Mode::kRun) {
    bus_fault_ = false;
    for (auto& j : joints_) {
      j.controller_lost = false;
      j.late_in_row = 0;
      j.enabled_in_run = false;
    }
  }
  mode_ = mode;
}

void StopPolicy::step(const CycleInput& in, CycleOutput& out) noexcept {
  if (in.mode != mode_) {
    enter(in.mode, in.now_ns);
  }
  for (const auto& j : in.joints) {
    bus_fault_ |= j.lost;  // after enter(): a drive lost as RUNNING begins still counts
  }
  const Mode mode = mode_;
  if (mode == Mode::kStopCat1 && !stop_done_ &&
      (all_still(in, config_.still_velocity_rad_s) ||
       in.now_ns - stop_started_ns_ > config_.stop_timeout_ns)) {
    stop_done_ = true;
  }
  const bool stop_everything = bus_fault_ && mode == Mode::kRun;
  const bool follow =
      mode == Mode::kRun || mode == Mode::kStopCat2 || (mode == Mode::kStopCat1 && !stop_done_);
  for (std::size_t k = 0; k < joints_.size(); ++k) {
    const JointCycleInput& j = in.joints[k];
    JointMemory& memory = joints_[k];
    JointCycleOutput& o = out.joints[k];
    const bool enabled = j.drive_state == DriveState::kOperationEnabled;
    const bool faulted = j.drive_state == DriveState::kFault;
    std::int16_t mv = j.command_arrived ? j.command_mv : std::int16_t{0};
    o.late = !j.command_arrived && enabled;
    o.substituted = false;
    if (j.command_arrived) {
      memory.late_in_row = 0;
    } else if (enabled) {
      ++memory.late_in_row;
    }
    if (follow && !j.command_arrived && memory.late_in_row > 0) {
      if (memory.late_in_row <= config_.max_late_cycles) {
        mv = memory.last_mv;
        o.substituted = true;
      } else {
        memory.controller_lost = true;
      }
    }
    if (mode == Mode::kNoSafety || stop_everything || (follow && memory.controller_lost)) {
      o.request = DriveRequest::kQuickStop;
      mv = 0;
    } else if (follow) {
      // A fault is reset only as a RUNNING begins (after the operator's reset). A drive that
      // faults once it ran, or during a stop, stays in Fault: never re-energised unasked.
      const bool may_reset = mode == Mode::kRun && !memory.enabled_in_run;
      o.request = !faulted  ? DriveRequest::kEnableOperation
                  : may_reset ? DriveRequest::kFaultReset
                              : DriveRequest::kDisableVoltage;
    } else if (mode == Mode::kStopCat1 && stop_done_) {
      o.request = DriveRequest::kShutdown;  // brake engages
      mv = 0;
    } else {
      o.request = faulted && mode == Mode::kHold ? DriveRequest::kFaultReset
                                                 : DriveRequest::kDisableVoltage;
      mv = 0;
    }
    if (!enabled) {
      mv = 0;
    }
    memory.enabled_in_run |= enabled && mode == Mode::kRun;
    memory.last_mv = mv;
    o.voltage_mv = mv;
  }
}

}  // namespace mrac::gateway
