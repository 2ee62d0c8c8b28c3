#pragma once
/// A controlled stop (IEC 60204-1 Cat 1/2) of one joint: the time-optimal jerk-limited
/// deceleration from (position, velocity, acceleration) to rest, then hold. Jerk is piecewise
/// constant (at most three phases), so the acceleration is continuous and within its limit.
#include <array>

#include "mrac/planning/types.hpp"

namespace mrac::planning {

class ControlledStop {
 public:
  /// At rest at 0 rad.
  ControlledStop() = default;

  /// Plans the stop from `start` (a measured state has zero acceleration). The start
  /// acceleration is clamped to ±`acceleration_limit_rad_s2`; both limits must be > 0.
  ControlledStop(const Setpoint& start, double acceleration_limit_rad_s2,
                 double jerk_limit_rad_s3) noexcept;

  /// The stop at `t_s` after its start; before 0 the start state, after the end at rest.
  /// Real-time: no allocation, locks or I/O.
  Setpoint sample(double t_s) const noexcept;

  /// Time from the start to rest [s].
  double duration_s() const noexcept { return end_s_; }
  /// Where the joint comes to rest.
  double final_position_rad() const noexcept { return final_position_rad_; }

 private:
  /// One constant-jerk phase, starting at `start_s` in state (p, v, a).
  struct Phase {
    double start_s = 0.0;
    double position_rad = 0.0;
    double velocity_rad_s = 0.0;
    double acceleration_rad_s2 = 0.0;
    double jerk_rad_s3 = 0.0;
  };

  std::array<Phase, 3> phases_{};
  double end_s_ = 0.0;
  double final_position_rad_ = 0.0;
};

}  // namespace mrac::planning
