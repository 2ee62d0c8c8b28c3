#pragma once
/// Bandwidth back-off for MracDr's disturbance observer. A payload lowers a compliant joint's
/// resonance into the observer's band (on arm4.yaml joint 4 from about 20 Hz to 6 Hz), and the
/// observer loop then oscillates. This watches the oscillation in the compensation it produces
/// and lowers the observer's bandwidth while it lasts:
///   c_bp = HP_3(HP_3(LP_60(c)))  (first-order stages, corners in rad/s),  P ← P + α·(c_bp² − P)  (α fast up, slow down),
///   ωf_eff = ωf_min + (ωf − ωf_min) / (1 + P / c_limit²).
/// It needs no model of the plant: only the level of oscillation the user tolerates.
#include "mrac/common/error.hpp"

namespace mrac::control {

struct ObserverBackoffParams {
  double bandwidth_rad_s = 0.0;      ///< ωf, the observer's configured bandwidth
  double min_bandwidth_rad_s = 0.0;  ///< ωf_min, the floor (> 0, ≤ ωf)
  double limit_v = 0.0;              ///< c_limit: RMS of c_bp at which ωf_eff is half-way [V]
  double attack_s = 0.2;             ///< time constant of P while it rises [s]
  double release_s = 10.0;           ///< time constant of P while it falls [s]
};

Result<void> validate(const ObserverBackoffParams& params);

class ObserverBackoff {
 public:
  static Result<ObserverBackoff> create(const ObserverBackoffParams& params, double period_s);

  /// Takes the compensation c [V] of this cycle; returns ωf_eff [rad/s] for the next one.
  /// Real-time: no allocation, locks or I/O.
  double update(double compensation_v) noexcept;
  /// Real-time: no allocation, locks or I/O.
  void reset() noexcept;

  double bandwidth_rad_s() const noexcept { return bandwidth_rad_s_; }
  /// RMS of the band-passed compensation [V].
  double oscillation_v() const noexcept;

 private:
  ObserverBackoff() = default;

  ObserverBackoffParams params_{};
  double high_pass_smoothing_ = 0.0;
  double attack_smoothing_ = 0.0;
  double release_smoothing_ = 0.0;
  double low_pass_smoothing_ = 0.0;
  double smooth_compensation_v_ = 0.0;
  double slow_compensation_v_ = 0.0;
  double slow_once_v_ = 0.0;
  double power_v2_ = 0.0;
  double bandwidth_rad_s_ = 0.0;
  bool started_ = false;
};

}  // namespace mrac::control
