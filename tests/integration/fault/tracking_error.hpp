#pragma once
/// The standby tests' tracking error from a recording: each JointState against the latest
/// JointSetpoint received before it.
#include <cstddef>
#include <utility>

#include "fault_run.hpp"

namespace mrac::test {

/// Sum of squared |theta_d - theta| [deg^2] and count for joint `joint` over JointStates
/// received in [from, to], each against the latest JointSetpoint received before it.
inline std::pair<double, int> squared_tracking_error(const FaultRun& run, int joint,
                                                     double from_ns, double to_ns) {
  constexpr double kDegPerRad = 57.29577951308232;
  const auto setpoints = of_joint(run.rows("JointSetpoint"), joint);
  const auto states = of_joint(run.rows("JointState"), joint);
  std::size_t s = 0;
  double sum = 0;
  int n = 0;
  for (const auto& r : states) {
    const double t = r.at("receive_ns");
    while (s + 1 < setpoints.size() && setpoints[s + 1].at("receive_ns") <= t) {
      ++s;
    }
    if (t < from_ns || t > to_ns || setpoints.empty() || setpoints[s].at("receive_ns") > t) {
      continue;
    }
    const double e = (setpoints[s].at("position_rad") - r.at("position_rad")) * kDegPerRad;
    sum += e * e;
    ++n;
  }
  return {sum, n};
}

}  // namespace mrac::test
