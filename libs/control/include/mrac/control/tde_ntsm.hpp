#pragma once
/// The TDE-NTSM baseline, eq. (18): time-delay estimation with a nonsingular terminal sliding
/// mode, after Jin et al. (the paper's ref. [15]).
#include "mrac/common/error.hpp"
#include "mrac/control/types.hpp"

namespace mrac::control {

struct TdeNtsmParams {
  double inertia_v_s2_per_deg = 0.0;   ///< M̄, the equivalent inertia in volts per deg/s²
  int exponent_a = 0;                  ///< a: odd, with 1 < a/b < 2
  int exponent_b = 0;                  ///< b: odd
  double surface_gain_c = 0.0;         ///< c in s = e + c·ė^(a/b)
  double switching_gain_deg_s2 = 0.0;  ///< k_sw
  double boundary_layer_deg = 0.0;     ///< δ of sat(s/δ), in the units of s
  double voltage_limit_v = kDefaultVoltageLimit_v;
};

Result<void> validate(const TdeNtsmParams& params);

/// x^p with the sign of x: sign(x)·|x|^p. Real-time: no allocation, locks or I/O.
double signed_power(double x, double p) noexcept;

/// u(k) = u(k−1) − M̄·θ̈(k−1) + M̄·[θ̈d + (b/a)·c⁻¹·ė^(2−a/b) + k_sw·sat(s/δ)],
/// s = e + c·ė^(a/b), e = θd − θ, with sign-preserving powers. θ̈(k−1) is the backward
/// difference of the measured velocity, (θ̇(k) − θ̇(k−1))/dt: the acceleration that u(k−1)
/// produced. On the first step after reset the time-delay term is zero.
class TdeNtsm {
 public:
  static Result<TdeNtsm> create(const TdeNtsmParams& params, double period_s);

  /// Real-time: no allocation, locks or I/O.
  LawOutput step(const MeasurementDeg& measurement, const SetpointDeg& setpoint,
                 double dt_s) noexcept;
  /// Real-time: no allocation, locks or I/O.
  void reset() noexcept;
  /// disturbance_estimate is the time-delay term u(k−1) − M̄·θ̈(k−1).
  LawDiagnostics diagnostics() const noexcept { return diagnostics_; }
  /// The sliding variable s of the last step [deg].
  double sliding_variable() const noexcept { return sliding_variable_; }
  const TdeNtsmParams& params() const noexcept { return params_; }

 private:
  TdeNtsm() = default;

  TdeNtsmParams params_{};
  double ratio_ = 0.0;  // a/b
  double previous_command_v_ = 0.0;
  double previous_velocity_deg_s_ = 0.0;
  double sliding_variable_ = 0.0;
  bool started_ = false;
  LawDiagnostics diagnostics_{};
};

}  // namespace mrac::control
