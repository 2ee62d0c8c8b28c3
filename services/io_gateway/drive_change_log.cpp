#include "drive_change_log.hpp"

#include <spdlog/spdlog.h>

#include <string>

#include "mrac/safety/safety_types.hpp"

namespace mrac::gateway {
namespace {

// Why the policy asked what it asked of joint `i` this cycle.
std::string cause(int i, const CycleInput& in, const StopPolicy& policy, const SafetyGate& gate) {
  if (gate.fault_reason() != safety::Reason::kNone) {
    return std::string("gateway fault: ") + safety::to_string(gate.fault_reason()) +
           (gate.fault_joint() > 0 ? ", joint " + std::to_string(gate.fault_joint()) : "");
  }
  if (policy.bus_fault()) {
    return "bus fault: a drive was lost";
  }
  if (policy.controller_lost(i)) {
    return "joint " + std::to_string(i + 1) + "'s controller lost (late commands)";
  }
  return std::string("mode ") + to_string(in.mode);
}

}  // namespace

const char* to_string(Mode mode) noexcept {
  switch (mode) {
    case Mode::kHold:
      return "hold (not RUNNING)";
    case Mode::kRun:
      return "run";
    case Mode::kStopCat0:
      return "category 0 stop";
    case Mode::kStopCat1:
      return "category 1 stop";
    case Mode::kStopCat2:
      return "category 2 stop";
    case Mode::kNoSafety:
      return "no SafetyState from the supervisor";
  }
  return "unknown";
}

const char* to_string(drive::DriveRequest request) noexcept {
  switch (request) {
    case drive::DriveRequest::kEnableOperation:
      return "enable operation";
    case drive::DriveRequest::kDisableOperation:
      return "disable operation";
    case drive::DriveRequest::kShutdown:
      return "shutdown";
    case drive::DriveRequest::kDisableVoltage:
      return "disable voltage";
    case drive::DriveRequest::kQuickStop:
      return "quick stop";
    case drive::DriveRequest::kFaultReset:
      return "fault reset";
  }
  return "unknown";
}

void DriveChangeLog::update(const CycleInput& in, const CycleOutput& out, const StopPolicy& policy,
                            const SafetyGate& gate,
                            const std::array<std::uint16_t, kJointCount>& emcy_codes) {
  for (int i = 0; i < kJointCount; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const auto request = out.joints[k].request;
    if (request != requests_[k]) {
      const auto level = request == drive::DriveRequest::kEnableOperation ? spdlog::level::info
                                                                          : spdlog::level::warn;
      spdlog::log(level, "drive {}: {} (was {}): {}", i + 1, to_string(request),
                  to_string(requests_[k]), cause(i, in, policy, gate));
      requests_[k] = request;
    }
    const auto& state = in.joints[k].drive_state;
    if (state != states_[k]) {
      if (state == drive::DriveState::kFault) {
        spdlog::error("drive {}: entered Fault (last EMCY 0x{:04X}{})", i + 1, emcy_codes[k],
                      emcy_codes[k] == 0 ? ", none received" : "");
      } else if (states_[k] == drive::DriveState::kFault && state) {
        spdlog::info("drive {}: out of Fault, now {}", i + 1, drive::to_string(*state));
      }
      states_[k] = state;
    }
  }
}

}  // namespace mrac::gateway
