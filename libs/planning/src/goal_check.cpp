#include "mrac/planning/goal_check.hpp"

#include <cmath>
#include <cstdio>

#include "mrac/common/units.hpp"

namespace mrac::planning {
namespace {

GoalCheck reject(Rejection rejection, std::size_t joint_index, Quantity quantity, double value,
                 double min, double max) noexcept {
  return {rejection, static_cast<std::uint8_t>(joint_index + 1), quantity, value, min, max};
}

bool inside(double value, double min, double max) noexcept { return value >= min && value <= max; }

const char* what_of(Rejection rejection) {
  switch (rejection) {
    case Rejection::kNone:
      return "accepted";
    case Rejection::kNotFinite:
      return "is not finite";
    case Rejection::kOutsideLimits:
      return "goal position is outside the joint limits";
    case Rejection::kVelocityScale:
      return "velocity scale is outside";
    case Rejection::kSinePeriod:
      return "sine period is outside";
    case Rejection::kSineVelocity:
      return "sine peak velocity A·2π/T exceeds the velocity limit";
    case Rejection::kSineAcceleration:
      return "sine peak acceleration A·(2π/T)² exceeds the acceleration limit";
    case Rejection::kSineOutsideLimits:
      return "sine range offset ± A leaves the joint limits";
    case Rejection::kBrakeOutsideLimits:
      return "braking from the current motion would end outside the joint limits";
    case Rejection::kDuration:
      return "run time is outside";
  }
  return "rejected";
}

/// "2.2689 rad (130.00°)" or "0.5000 rad/s (28.65°/s)", for one quantity.
std::string format_value(Quantity quantity, double value) {
  char buffer[96];
  switch (quantity) {
    case Quantity::kPosition:
      std::snprintf(buffer, sizeof buffer, "%.4f rad (%.2f°)", value, deg_from_rad(value));
      break;
    case Quantity::kVelocity:
      std::snprintf(buffer, sizeof buffer, "%.4f rad/s (%.2f°/s)", value, deg_from_rad(value));
      break;
    case Quantity::kAcceleration:
      std::snprintf(buffer, sizeof buffer, "%.4f rad/s² (%.2f°/s²)", value, deg_from_rad(value));
      break;
    case Quantity::kTime:
      std::snprintf(buffer, sizeof buffer, "%.4g s", value);
      break;
    case Quantity::kRatio:
      std::snprintf(buffer, sizeof buffer, "%.4g", value);
      break;
  }
  return buffer;
}

}  // namespace

GoalCheck check_goal(const JointArray& goal_rad, const ArmLimits& limits) noexcept {
  for (std::size_t i = 0; i < kJointCount; ++i) {
    const JointLimits& l = limits[i];
    if (!std::isfinite(goal_rad[i])) {
      return reject(Rejection::kNotFinite, i, Quantity::kPosition, goal_rad[i], l.min_position_rad,
                    l.max_position_rad);
    }
    if (!inside(goal_rad[i], l.min_position_rad, l.max_position_rad)) {
      return reject(Rejection::kOutsideLimits, i, Quantity::kPosition, goal_rad[i],
                    l.min_position_rad, l.max_position_rad);
    }
  }
  return {};
}

GoalCheck check_velocity_scale(double velocity_scale) noexcept {
  if (!std::isfinite(velocity_scale)) {
    return {Rejection::kNotFinite, 0, Quantity::kRatio, velocity_scale, 0.0, 1.0};
  }
  if (!(velocity_scale > 0.0 && velocity_scale <= 1.0)) {
    return {Rejection::kVelocityScale, 0, Quantity::kRatio, velocity_scale, 0.0, 1.0};
  }
  return {};
}

GoalCheck check_sine(const SineJoints& sine, const ArmLimits& limits) noexcept {
  for (std::size_t i = 0; i < kJointCount; ++i) {
    const SineJoint& s = sine[i];
    const JointLimits& l = limits[i];
    if (!std::isfinite(s.offset_rad) || !std::isfinite(s.amplitude_rad) ||
        !std::isfinite(s.phase_rad)) {
      const double bad = !std::isfinite(s.offset_rad)      ? s.offset_rad
                         : !std::isfinite(s.amplitude_rad) ? s.amplitude_rad
                                                           : s.phase_rad;
      return reject(Rejection::kNotFinite, i, Quantity::kPosition, bad, l.min_position_rad,
                    l.max_position_rad);
    }
    if (!std::isfinite(s.period_s) || !(s.period_s >= kMinSinePeriod_s)) {
      return reject(std::isfinite(s.period_s) ? Rejection::kSinePeriod : Rejection::kNotFinite, i,
                    Quantity::kTime, s.period_s, kMinSinePeriod_s, HUGE_VAL);
    }
    const double peak_velocity = sine_peak_velocity_rad_s(s);
    if (peak_velocity > l.velocity_rad_s) {
      return reject(Rejection::kSineVelocity, i, Quantity::kVelocity, peak_velocity,
                    -l.velocity_rad_s, l.velocity_rad_s);
    }
    const double peak_acceleration = sine_peak_acceleration_rad_s2(s);
    if (peak_acceleration > l.acceleration_rad_s2) {
      return reject(Rejection::kSineAcceleration, i, Quantity::kAcceleration, peak_acceleration,
                    -l.acceleration_rad_s2, l.acceleration_rad_s2);
    }
    const double a = std::abs(s.amplitude_rad);
    if (!inside(s.offset_rad - a, l.min_position_rad, l.max_position_rad)) {
      return reject(Rejection::kSineOutsideLimits, i, Quantity::kPosition, s.offset_rad - a,
                    l.min_position_rad, l.max_position_rad);
    }
    if (!inside(s.offset_rad + a, l.min_position_rad, l.max_position_rad)) {
      return reject(Rejection::kSineOutsideLimits, i, Quantity::kPosition, s.offset_rad + a,
                    l.min_position_rad, l.max_position_rad);
    }
  }
  return {};
}

GoalCheck check_duration(double duration_s) noexcept {
  if (!std::isfinite(duration_s)) {
    return {Rejection::kNotFinite, 0, Quantity::kTime, duration_s, 0.0, HUGE_VAL};
  }
  if (duration_s < 0.0) {
    return {Rejection::kDuration, 0, Quantity::kTime, duration_s, 0.0, HUGE_VAL};
  }
  return {};
}

std::string describe(const GoalCheck& check) {
  if (check.ok()) {
    return "accepted";
  }
  const std::string who =
      check.joint == 0 ? std::string() : "joint " + std::to_string(check.joint) + ": ";
  const std::string value = format_value(check.quantity, check.value);
  switch (check.rejection) {
    case Rejection::kNotFinite:
      return who + "value " + value + " " + what_of(check.rejection) + " (allowed [" +
             format_value(check.quantity, check.min) + ", " +
             format_value(check.quantity, check.max) + "])";
    case Rejection::kVelocityScale:
    case Rejection::kSinePeriod:
    case Rejection::kDuration: {
      const std::string max =
          std::isfinite(check.max) ? format_value(check.quantity, check.max) : std::string("inf");
      return who + what_of(check.rejection) + " [" + format_value(check.quantity, check.min) +
             ", " + max + "]: " + value;
    }
    case Rejection::kSineVelocity:
    case Rejection::kSineAcceleration:
      return who + what_of(check.rejection) + ": " + value + " > " +
             format_value(check.quantity, check.max);
    default:
      return who + what_of(check.rejection) + ": " + value + " not in [" +
             format_value(check.quantity, check.min) + ", " +
             format_value(check.quantity, check.max) + "]";
  }
}

}  // namespace mrac::planning
