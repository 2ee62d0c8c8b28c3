#pragma once
/// Unit conversions. Topics carry SI units; the paper's gains use degrees.
#include <numbers>

namespace mrac {

inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;
inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;
inline constexpr double kGravity_m_s2 = 9.80665;

constexpr double deg_from_rad(double rad) { return rad * kDegPerRad; }
constexpr double rad_from_deg(double deg) { return deg * kRadPerDeg; }

}  // namespace mrac
