#pragma once
/// The gateway's log of what it does to each drive, with the cause: every quick stop,
/// disable, shutdown, fault reset and enable, and every drive that enters Fault. Called once a
/// cycle after the RPDOs went out; it logs only on a change, so a steady cycle costs a compare.
#include <array>
#include <cstdint>
#include <optional>

#include "mrac/drive/cia402.hpp"
#include "mrac/drive/drive_proxy.hpp"
#include "mrac/gateway/safety_gate.hpp"
#include "mrac/gateway/stop_policy.hpp"

namespace mrac::gateway {

class DriveChangeLog {
 public:
  /// `emcy_codes`: each drive's last EMCY error code (0: none).
  void update(const CycleInput& in, const CycleOutput& out, const StopPolicy& policy,
              const SafetyGate& gate, const std::array<std::uint16_t, kJointCount>& emcy_codes);

 private:
  std::array<drive::DriveRequest, kJointCount> requests_{
      drive::DriveRequest::kDisableVoltage, drive::DriveRequest::kDisableVoltage,
      drive::DriveRequest::kDisableVoltage, drive::DriveRequest::kDisableVoltage};
  std::array<std::optional<drive::DriveState>, kJointCount> states_{};
};

/// "category 1 stop", "hold (not RUNNING)", ...: a mode for logs.
const char* to_string(Mode mode) noexcept;
/// "enable operation", "quick stop", ...: a request for logs.
const char* to_string(drive::DriveRequest request) noexcept;

}  // namespace mrac::gateway
