#pragma once
/// The PID baseline, eq. (17), and the Ziegler–Nichols helper the paper tunes it with.
#include "mrac/common/error.hpp"
#include "mrac/control/types.hpp"

namespace mrac::control {

/// u = Kp·e + Ki·∫e + Kd·ė with e = θd − θ (paper units: V/deg, V/(deg·s), V·s/deg).
struct PidGains {
  double kp_v_per_deg = 0.0;
  double ki_v_per_deg_s = 0.0;
  double kd_v_s_per_deg = 0.0;
};

/// Ziegler–Nichols' closed-loop ("second") method: Kp = 0.6·Ku, Ti = Tu/2, Td = Tu/8, returned
/// as Ki = Kp/Ti and Kd = Kp·Td. `ultimate_gain_v_per_deg` is Ku, `ultimate_period_s` is Tu.
PidGains ziegler_nichols(double ultimate_gain_v_per_deg, double ultimate_period_s) noexcept;

struct PidParams {
  PidGains gains;
  /// Time constant of the first-order low-pass on the error derivative; 0 = unfiltered.
  double derivative_filter_time_constant_s = 0.0;
  double voltage_limit_v = kDefaultVoltageLimit_v;
};

Result<void> validate(const PidParams& params);

/// Parallel PID. The derivative acts on the error, ė = θ̇d − θ̇ (the measured velocity is
/// already a backward difference of position), through the low-pass filter. Anti-windup by
/// conditional integration: the integral holds while the output saturates in the direction in
/// which the error pushes it.
class Pid {
 public:
  static Result<Pid> create(const PidParams& params, double period_s);

  /// Real-time: no allocation, locks or I/O.
  LawOutput step(const MeasurementDeg& measurement, const SetpointDeg& setpoint,
                 double dt_s) noexcept;
  /// Real-time: no allocation, locks or I/O.
  void reset() noexcept;
  LawDiagnostics diagnostics() const noexcept { return diagnostics_; }
  /// ∫e dt [deg·s].
  double integral_deg_s() const noexcept { return integral_deg_s_; }
  const PidParams& params() const noexcept { return params_; }

 private:
  Pid() = default;

  PidParams params_{};
  double derivative_smoothing_ = 1.0;  // 1 − exp(−T/τ), 1 when unfiltered
  double integral_deg_s_ = 0.0;
  double filtered_error_rate_deg_s_ = 0.0;
  bool started_ = false;
  LawDiagnostics diagnostics_{};
};

}  // namespace mrac::control
