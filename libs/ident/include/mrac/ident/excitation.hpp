#pragma once
/// The bounded excitation of one joint for its identification (docs/commissioning.md): a random
/// binary voltage with random hold times (broadband up to ~1/(2·min hold)), on top of a weak
/// proportional pull back to the start pose; its amplitude grows while the motion stays well
/// inside the position window and the velocity limit, and shrinks when it nears them. If a
/// bound would still be crossed, step() says so and the caller must stop with zero command.
#include <cstdint>

#include "mrac/common/error.hpp"

namespace mrac::ident {

/// The limits the excitation keeps to; all of them are hard (crossing one aborts).
struct ExcitationBounds {
  double voltage_limit_v = 2.0;       ///< |u| budget, feedback included
  double position_window_deg = 10.0;  ///< |θ − θ_start| limit
  double max_velocity_deg_s = 60.0;   ///< |θ̇| limit (θ̇: low-passed position differences)
};

struct ExcitationParams {
  ExcitationBounds bounds;
  double start_s = 0.0;      ///< the excitation runs in [start_s, start_s + duration_s);
  double duration_s = 20.0;  ///< outside it the joint is only held at its start pose
  double min_hold_s = 0.01;  ///< random hold time of each level, uniform in [min, max]
  double max_hold_s = 0.06;
  /// Pull back to the start pose [V/deg]; 0: centering_fraction·voltage_limit/window.
  double centering_gain_v_per_deg = 0.0;
  double centering_fraction = 0.1;
  /// Outside the excitation window the pull is firmer, hold_fraction·voltage_limit/window, so
  /// that a held joint barely moves while a neighbour is excited (its reaction would otherwise
  /// enter the neighbour's fit as inertia).
  double hold_fraction = 0.5;
  /// The amplitude starts at this fraction of the budget and adapts every segment_s.
  double initial_amplitude_fraction = 0.02;
  double segment_s = 0.5;
  /// Grow while peaks stay below grow_below·bound, shrink above shrink_above·bound.
  double grow_below = 0.45;
  double shrink_above = 0.7;
  /// Abort when θ + θ̇·prediction_s would leave the window.
  double prediction_s = 0.05;
  /// Time constant of the low-pass on Δθ/Δt that gives θ̇ for the bounds: a compliant link's
  /// vibration (~20 Hz on joint 4 of arm4.yaml) and the encoder's steps are not motion.
  double velocity_filter_s = 0.02;
  std::uint64_t seed = 1;
};

/// Every bound > 0 and finite, holds 0 < min <= max, fractions in (0, 1); errors name the field.
Result<void> validate(const ExcitationParams& params);

enum class ExcitationStatus : std::uint8_t {
  kHolding,  ///< before or after the excitation: feedback only
  kExciting,
  kWindowWouldBeCrossed,
  kVelocityLimitCrossed,
};

/// "position window would be crossed", ...
const char* to_string(ExcitationStatus status) noexcept;
/// True for the statuses after which the caller must command 0 V and stop.
constexpr bool is_abort(ExcitationStatus status) noexcept {
  return status == ExcitationStatus::kWindowWouldBeCrossed ||
         status == ExcitationStatus::kVelocityLimitCrossed;
}

struct ExcitationOutput {
  double voltage_v = 0.0;  ///< 0 on an abort
  ExcitationStatus status = ExcitationStatus::kHolding;
};

/// What the excitation did, for the report.
struct ExcitationSummary {
  double final_amplitude_v = 0.0;
  double peak_voltage_v = 0.0;
  double peak_excursion_deg = 0.0;  ///< max |θ − θ_start|
  double peak_velocity_deg_s = 0.0;
  double start_position_deg = 0.0;
};

class ExcitationGenerator {
 public:
  /// `params` must be valid (validate()).
  explicit ExcitationGenerator(const ExcitationParams& params) noexcept;

  /// One cycle at time_s with the measured position; the first call fixes the start pose.
  /// `neighbour_bound_use` is the largest bound_use() of the arm's other joints: the amplitude
  /// also shrinks when this joint's excitation shakes a neighbour towards its bounds.
  /// Real-time: no allocation, locks or I/O.
  ExcitationOutput step(double time_s, double position_deg,
                        double neighbour_bound_use = 0.0) noexcept;
  /// How much of its bounds this joint used at the last step while it was only held (0 while
  /// it is excited itself): max(|θ − θ_start| / window, |θ̇| / max velocity).
  /// Real-time: no allocation, locks or I/O.
  double bound_use() const noexcept { return bound_use_; }
  /// Real-time: no allocation, locks or I/O.
  const ExcitationSummary& summary() const noexcept { return summary_; }
  bool finished(double time_s) const noexcept {
    return time_s >= params_.start_s + params_.duration_s;
  }
  const ExcitationParams& params() const noexcept { return params_; }

 private:
  double uniform() noexcept;
  void adapt_amplitude() noexcept;

  ExcitationParams params_;
  double centering_gain_v_per_deg_;
  double hold_gain_v_per_deg_;
  double amplitude_v_;
  double level_ = 1.0;
  double next_switch_s_ = 0.0;
  double segment_end_s_ = 0.0;
  double segment_peak_excursion_deg_ = 0.0;
  double segment_peak_velocity_deg_s_ = 0.0;
  double segment_peak_neighbour_use_ = 0.0;
  double bound_use_ = 0.0;
  double previous_position_deg_ = 0.0;
  double previous_time_s_ = 0.0;
  double velocity_deg_s_ = 0.0;
  bool started_ = false;
  std::uint64_t rng_;
  ExcitationSummary summary_{};
};

}  // namespace mrac::ident
