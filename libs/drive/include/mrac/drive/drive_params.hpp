#pragma once
/// Parameters of the drives and of the bus, as loaded from the `drives:` and `bus:` sections of
/// the robot YAML (libs/config/drive_config.hpp). Plain data; defaults are the documented ones.
#include <cstdint>
#include <optional>
#include <string>

#include "mrac/drive/pdo.hpp"

namespace mrac::drive {

/// Object 0x6007: what a drive does when the connection to the master is lost (heartbeat
/// consumer timeout, NMT stop, reset communication).
enum class AbortConnectionOption : std::int16_t {
  kNoAction = 0,
  kFault = 1,
  kDisableVoltage = 2,
  kQuickStop = 3,
};

/// Object 0x605A: how the quick stop function stops the motor. Voltage ramps replace the
/// CiA 402 deceleration ramps, since these drives are commanded in voltage. Codes 3, 4, 7, 8
/// (current and voltage limit) are not supported.
enum class QuickStopOption : std::int16_t {
  kDisableDrive = 0,       ///< 0 V at once, then Switch on disabled
  kSlowDownRamp = 1,       ///< ramp at slow_down_ramp_v_per_s, then Switch on disabled
  kQuickStopRamp = 2,      ///< ramp at quick_stop_ramp_v_per_s, then Switch on disabled
  kSlowDownRampStay = 5,   ///< ramp at slow_down_ramp_v_per_s, stay in Quick stop active
  kQuickStopRampStay = 6,  ///< ramp at quick_stop_ramp_v_per_s, stay in Quick stop active
};

std::optional<AbortConnectionOption> abort_connection_option_from(std::int16_t code) noexcept;
std::optional<QuickStopOption> quick_stop_option_from(std::int16_t code) noexcept;

/// The `drives:` section: CANopen timing and the options every drive powers up with.
struct DriveParams {
  std::uint16_t heartbeat_producer_ms = 100;         ///< 0x1017 of each drive at power-up
  std::uint16_t master_heartbeat_producer_ms = 50;   ///< the gateway's heartbeat (node 0x7F)
  std::uint16_t master_heartbeat_consumer_ms = 150;  ///< written by the gateway to 0x1016 sub 1
  std::uint16_t drive_heartbeat_timeout_ms = 300;    ///< gateway: a drive silent this long faults
  AbortConnectionOption abort_connection_option = AbortConnectionOption::kQuickStop;  ///< 0x6007
  QuickStopOption quick_stop_option = QuickStopOption::kQuickStopRamp;                ///< 0x605A
  double quick_stop_ramp_v_per_s = 50.0;     ///< 5 V to 0 V in 100 ms
  double slow_down_ramp_v_per_s = 10.0;      ///< 5 V to 0 V in 500 ms
  std::uint32_t over_current_time_ms = 500;  ///< at the current limit this long: fault
  std::uint32_t sync_timeout_ms = 100;       ///< arm_sim: no SYNC this long, free-run in real time
  std::uint32_t sdo_timeout_ms = 100;        ///< gateway: SDO client timeout
};

/// The `bus:` section.
struct BusParams {
  std::string uri = "caneth:11898@127.0.0.1:11899";  ///< see libs/can
  Mapping mapping = Mapping::kDefault;
  std::optional<double> bitrate_bps;  ///< set for a physical bus: enables the bus load check
};

}  // namespace mrac::drive
