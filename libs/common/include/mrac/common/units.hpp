#pragma once
/// Unit conversions. Topics carry SI units; the paper's gains use degrees.
#include <cstdint>
#include <numbers>

namespace mrac {

inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;
inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;
inline constexpr double kGravity_m_s2 = 9.80665;

constexpr double deg_from_rad(double rad) { return rad * kDegPerRad; }
constexpr double rad_from_deg(double deg) { return deg * kRadPerDeg; }

/// Seconds -> nanoseconds, truncated: the durations that options and config files give in s.
constexpr std::int64_t ns_from_s(double s) { return static_cast<std::int64_t>(s * 1e9); }
/// Milliseconds -> nanoseconds: the durations that CANopen objects give in ms.
constexpr std::int64_t ns_from_ms(std::int64_t ms) { return ms * 1'000'000; }

}  // namespace mrac
