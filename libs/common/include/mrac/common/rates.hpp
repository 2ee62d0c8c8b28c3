#pragma once
/// The control rates the system supports, for every tool's `--rate` and the launch variable
/// `rate_hz`: one range, so that a rate one process accepts every process accepts.
/// 10 Hz is the slowest cycle whose deadlines still catch a dead process within a second;
/// 2 kHz is twice the fastest rate measured (docs/performance.md, 1 kHz).
namespace mrac {

inline constexpr double kMinControlRate_hz = 10.0;
inline constexpr double kMaxControlRate_hz = 2000.0;

}  // namespace mrac
