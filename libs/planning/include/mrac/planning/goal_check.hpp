#pragma once
/// Validation of motion goals against the joint limits. The checks are allocation-free so that
/// a loop can run them; describe() turns a rejection into a message off the hot path.
#include <cstdint>
#include <string>

#include "mrac/planning/sine.hpp"
#include "mrac/planning/types.hpp"

namespace mrac::planning {

enum class Rejection : std::uint8_t {
  kNone,
  kNotFinite,           ///< NaN or infinite
  kOutsideLimits,       ///< a goal position outside [min, max]
  kVelocityScale,       ///< not in (0, 1]
  kSinePeriod,          ///< period below kMinSinePeriod_s
  kSineVelocity,        ///< A·2π/T above the velocity limit
  kSineAcceleration,    ///< A·(2π/T)² above the acceleration limit
  kSineOutsideLimits,   ///< offset ± A outside [min, max]
  kBrakeOutsideLimits,  ///< braking from the current motion would leave [min, max]
  kDuration,            ///< a negative run time
};

/// What a value is measured in, for the message.
enum class Quantity : std::uint8_t { kPosition, kVelocity, kAcceleration, kTime, kRatio };

/// The verdict on a goal: which joint (1-4, 0 for all), what, the value and its allowed range.
struct GoalCheck {
  Rejection rejection = Rejection::kNone;
  std::uint8_t joint = 0;
  Quantity quantity = Quantity::kRatio;
  double value = 0.0;
  double min = 0.0;
  double max = 0.0;

  bool ok() const noexcept { return rejection == Rejection::kNone; }
};

inline constexpr double kMinSinePeriod_s = 0.1;

/// Every goal position finite and within its joint's [min, max].
GoalCheck check_goal(const JointArray& goal_rad, const ArmLimits& limits) noexcept;

/// A point-to-point velocity scale in (0, 1].
GoalCheck check_velocity_scale(double velocity_scale) noexcept;

/// Every sinusoid finite, with period >= kMinSinePeriod_s, peak velocity and acceleration
/// within the limits, and offset ± |A| within [min, max]. Jerk is not bounded: the paper's
/// sinusoid starts with a velocity step.
GoalCheck check_sine(const SineJoints& sine, const ArmLimits& limits) noexcept;

/// A run time: finite and >= 0 (0 = until replaced).
GoalCheck check_duration(double duration_s) noexcept;

/// "joint 2: goal position 2.2689 rad (130.00°) is outside the joint limits [-2.0944, 2.0944]
/// rad ([-120.00°, 120.00°])". Allocates: not for the hot path.
std::string describe(const GoalCheck& check);

}  // namespace mrac::planning
