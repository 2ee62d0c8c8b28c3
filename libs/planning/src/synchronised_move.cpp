#include "mrac/planning/synchronised_move.hpp"

#include <algorithm>
#include <cmath>

namespace mrac::planning {
namespace {

/// Keeps the sampled peaks strictly inside the limits despite rounding.
constexpr double kDurationMargin = 1.0 + 1e-9;

/// The shortest septic duration over `distance_rad` within the three limits:
/// peak velocity c_v·d/T, acceleration c_a·d/T², jerk c_j·d/T³.
double shortest_travel_s(double distance_rad, double velocity_rad_s, double acceleration_rad_s2,
                         double jerk_rad_s3) noexcept {
  const double d = std::abs(distance_rad);
  return std::max({kSepticPeakVelocity * d / velocity_rad_s,
                   std::sqrt(kSepticPeakAcceleration * d / acceleration_rad_s2),
                   std::cbrt(kSepticPeakJerk * d / jerk_rad_s3)});
}

}  // namespace

SepticPoint septic(double tau) noexcept {
  if (tau <= 0.0) {
    return {};
  }
  if (tau >= 1.0) {
    return {1.0, 0.0, 0.0, 0.0};
  }
  const double t2 = tau * tau;
  const double t3 = t2 * tau;
  const double u = 1.0 - tau;
  const double u2 = u * u;
  return {t3 * tau * (35.0 + tau * (-84.0 + tau * (70.0 - 20.0 * tau))),
          140.0 * t3 * u2 * u,                  // 140 τ³ (1 − τ)³
          420.0 * t2 * u2 * (1.0 - 2.0 * tau),  // 420 τ² (1 − τ)² (1 − 2τ)
          840.0 * tau * u * (1.0 - 5.0 * tau + 5.0 * t2)};
}

SynchronisedMove::SynchronisedMove(const JointSetpoints& start, const JointArray& goal_rad,
                                   const ArmLimits& limits, double velocity_scale) noexcept
    : goal_rad_(goal_rad) {
  for (std::size_t i = 0; i < kJointCount; ++i) {
    brakes_[i] = ControlledStop(start[i], limits[i].acceleration_rad_s2, limits[i].jerk_rad_s3);
    travel_start_rad_[i] = brakes_[i].final_position_rad();
    brake_s_ = std::max(brake_s_, brakes_[i].duration_s());
    travel_s_ = std::max(travel_s_,
                         shortest_travel_s(goal_rad[i] - travel_start_rad_[i],
                                           velocity_scale * limits[i].velocity_rad_s,
                                           limits[i].acceleration_rad_s2, limits[i].jerk_rad_s3));
  }
  travel_s_ *= kDurationMargin;
}

JointSetpoints SynchronisedMove::sample(double t_s) const noexcept {
  JointSetpoints out{};
  if (t_s < brake_s_) {
    for (std::size_t i = 0; i < kJointCount; ++i) {
      out[i] = brakes_[i].sample(t_s);
    }
    return out;
  }
  const double travel_t_s = t_s - brake_s_;
  if (travel_t_s >= travel_s_) {
    for (std::size_t i = 0; i < kJointCount; ++i) {
      out[i] = {goal_rad_[i], 0.0, 0.0};
    }
    return out;
  }
  const SepticPoint p = septic(travel_t_s / travel_s_);
  for (std::size_t i = 0; i < kJointCount; ++i) {
    const double distance_rad = goal_rad_[i] - travel_start_rad_[i];
    out[i] = {travel_start_rad_[i] + distance_rad * p.s, distance_rad * p.ds / travel_s_,
              distance_rad * p.d2s / (travel_s_ * travel_s_)};
  }
  return out;
}

}  // namespace mrac::planning
