#pragma once
/// A dead zone on the adaptation's error s, as wide as a multiple of the s that the position
/// sensor's noise alone produces; the noise is measured on line from the position samples.
#include <array>

#include "mrac/common/error.hpp"

namespace mrac::control {

struct NoiseDeadZoneParams {
  double width_sigmas = 0.0;  ///< dead zone half-width in standard deviations of s; 0 = off
  double p12 = 0.0;           ///< s = p12·e1 + p22·e2f, as the adaptation forms it
  double p22 = 0.0;
  /// Smoothing 1 − exp(−T/τ) of the low-pass on the velocity error e2f (1 = unfiltered).
  double velocity_filter_smoothing = 1.0;
  double noise_window_s = 5.0;  ///< time constant of the noise variance estimate
};

Result<void> validate(const NoiseDeadZoneParams& params);

/// The noise σ of the position is estimated from the third difference of the samples,
/// Δ³θ = θ(n) − 3θ(n−1) + 3θ(n−2) − θ(n−3), whose variance is 20σ² for white noise (the
/// motion itself adds only its jerk·T³, even in a transient). With the velocity taken as Δθ/T and
/// low-pass filtered with smoothing α, the noise part of s has variance
///   σ²·(p12² + 2·p12·p22·α/T + p22²·2α²/((2 − α)·T²)).
/// apply(s) returns s − clamp(s, −δ, δ) with δ = width_sigmas·σ_s: a continuous dead zone.
class NoiseDeadZone {
 public:
  static Result<NoiseDeadZone> create(const NoiseDeadZoneParams& params, double period_s);

  /// Feeds one position sample [deg]. Real-time: no allocation, locks or I/O.
  void observe(double position_deg) noexcept;
  /// Real-time: no allocation, locks or I/O.
  double apply(double sliding_error) const noexcept;
  /// Real-time: no allocation, locks or I/O.
  void reset() noexcept;

  double position_noise_deg() const noexcept;  ///< σ̂ of the position noise
  double width() const noexcept;               ///< δ, in the units of s

 private:
  NoiseDeadZone(const NoiseDeadZoneParams& params, double variance_smoothing,
                double s_per_position_noise)
      : params_(params),
        variance_smoothing_(variance_smoothing),
        s_per_position_noise_(s_per_position_noise) {}

  NoiseDeadZoneParams params_;
  double variance_smoothing_;     // 1 − exp(−T/noise_window_s)
  double s_per_position_noise_;   // σ_s / σ
  std::array<double, 3> history_deg_{};  // θ(n−1), θ(n−2), θ(n−3)
  int samples_ = 0;
  double third_difference_variance_ = 0.0;
};

}  // namespace mrac::control
