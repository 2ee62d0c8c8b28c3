#pragma once
/// A synchronised point-to-point move of all joints under velocity, acceleration and jerk
/// limits. A joint that is moving first brakes to rest (a ControlledStop); then every joint
/// travels on the same septic rest-to-rest profile s(τ) = 35τ⁴ − 84τ⁵ + 70τ⁶ − 20τ⁷ of one
/// common duration, so all arrive together, with continuous acceleration and jerk, and stop
/// exactly on the goal. The duration is the shortest for which every joint's scaled profile
/// respects all three of its limits.
#include "mrac/planning/controlled_stop.hpp"
#include "mrac/planning/types.hpp"

namespace mrac::planning {

/// The normalised septic profile and its derivatives at τ ∈ [0, 1].
struct SepticPoint {
  double s = 0.0;
  double ds = 0.0;
  double d2s = 0.0;
  double d3s = 0.0;
};
SepticPoint septic(double tau) noexcept;

/// Peaks of |s'|, |s''| and |s'''| over [0, 1] (at τ = 1/2, 1/2 ± 1/(2√5) and 1/2).
inline constexpr double kSepticPeakVelocity = 35.0 / 16.0;
inline constexpr double kSepticPeakAcceleration = 7.513188404399293;  // 84/(5√5)
inline constexpr double kSepticPeakJerk = 52.5;

class SynchronisedMove {
 public:
  /// At rest at 0 rad, already arrived.
  SynchronisedMove() = default;

  /// From each joint's current setpoint `start` to `goal_rad`. The velocity limits are scaled
  /// by `velocity_scale` ∈ (0, 1]; every limit must be > 0.
  SynchronisedMove(const JointSetpoints& start, const JointArray& goal_rad, const ArmLimits& limits,
                   double velocity_scale) noexcept;

  /// Setpoints `t_s` after the start; at and after duration_s() exactly the goal, at rest.
  /// Real-time: no allocation, locks or I/O.
  JointSetpoints sample(double t_s) const noexcept;

  /// Braking of the joints that were moving (0 when all were at rest) [s].
  double brake_duration_s() const noexcept { return brake_s_; }
  /// The common travel time after the brake phase [s].
  double travel_duration_s() const noexcept { return travel_s_; }
  double duration_s() const noexcept { return brake_s_ + travel_s_; }
  /// Where the brake phase leaves each joint: the start of the travel.
  const JointArray& travel_start_rad() const noexcept { return travel_start_rad_; }
  const JointArray& goal_rad() const noexcept { return goal_rad_; }

 private:
  std::array<ControlledStop, kJointCount> brakes_{};
  JointArray travel_start_rad_{};
  JointArray goal_rad_{};
  double brake_s_ = 0.0;
  double travel_s_ = 0.0;
};

}  // namespace mrac::planning
