#pragma once
/// Shared vocabulary of the control laws. Angles are in degrees, commands in volts: the paper's
/// gains (Table 1) are in these units. Topics carry SI units; convert at the service boundary.
#include <optional>
#include <string_view>

#include "mrac/msg/wire.hpp"

namespace mrac::control {

/// Default drive command limit of every law: the paper's ±5 V.
inline constexpr double kDefaultVoltageLimit_v = wire::kMaxVoltage_v;

/// What the joint's encoder gives: position and velocity (Δcounts/period on the real arm).
struct MeasurementDeg {
  double position_deg = 0.0;
  double velocity_deg_s = 0.0;
};

/// The desired motion θd, θ̇d, θ̈d from the trajectory planner.
struct SetpointDeg {
  double position_deg = 0.0;
  double velocity_deg_s = 0.0;
  double acceleration_deg_s2 = 0.0;
};

/// The drive command after the clamp; `saturated` is true when the clamp was active.
struct LawOutput {
  double voltage_v = 0.0;
  bool saturated = false;
};

enum class LawId { kPid, kTdeNtsm, kMrac, kMracDr };

/// "pid", "tde_ntsm", "mrac" or "mrac_dr".
std::string_view law_name(LawId id) noexcept;
/// The inverse of law_name(); nullopt for an unknown name.
std::optional<LawId> parse_law_id(std::string_view name) noexcept;

/// What a law exposes for logging and plots. Fields that a law lacks stay 0.
struct LawDiagnostics {
  double k1 = 0.0;   ///< MRAC position gain k̂1 [V/deg]
  double k2 = 0.0;   ///< MRAC velocity gain k̂2 [V·s/deg]
  double phi = 0.0;  ///< MRAC feedforward gain φ̂ [V/deg]
  double disturbance_estimate =
      0.0;  ///< voltage the law adds to cancel the estimated disturbance [V]
  double reference_position_deg = 0.0;
  double reference_velocity_deg_s = 0.0;
  double tracking_error_deg = 0.0;  ///< θd − θ for every law
};

/// Clamps `voltage_v` to ±`limit_v` and reports whether the clamp was active.
/// Real-time: no allocation, locks or I/O.
constexpr LawOutput clamp_voltage(double voltage_v, double limit_v) noexcept {
  if (voltage_v > limit_v) {
    return {limit_v, true};
  }
  if (voltage_v < -limit_v) {
    return {-limit_v, true};
  }
  return {voltage_v, false};
}

}  // namespace mrac::control
