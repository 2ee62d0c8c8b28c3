#pragma once
/// Vocabulary of the trajectory planner. Angles in radians, SI units throughout.
#include <array>
#include <cstddef>
#include <cstdint>

#include "mrac/msg/wire.hpp"

namespace mrac::planning {

inline constexpr std::size_t kJointCount = wire::kJointCount;

using JointArray = std::array<double, kJointCount>;

/// The desired motion of one joint at one instant.
struct Setpoint {
  double position_rad = 0.0;
  double velocity_rad_s = 0.0;
  double acceleration_rad_s2 = 0.0;
};

using JointSetpoints = std::array<Setpoint, kJointCount>;

/// What a joint measures: the start of a controlled stop.
struct MeasuredJoint {
  double position_rad = 0.0;
  double velocity_rad_s = 0.0;
};

using MeasuredJoints = std::array<MeasuredJoint, kJointCount>;

/// Limits of one joint. Positions bound goals; the others bound planned moves and stops.
struct JointLimits {
  double min_position_rad = 0.0;
  double max_position_rad = 0.0;
  double velocity_rad_s = 0.0;       ///< > 0
  double acceleration_rad_s2 = 0.0;  ///< > 0
  double jerk_rad_s3 = 0.0;          ///< > 0
};

using ArmLimits = std::array<JointLimits, kJointCount>;

/// The values of JointSetpoint.mode (docs/topics.md).
enum class MotionMode : std::uint8_t {
  kHold = 0,
  kSine = 1,
  kPointToPoint = 2,
  kControlledStop = 3,
};

}  // namespace mrac::planning
