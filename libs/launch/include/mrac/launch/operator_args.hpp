#pragma once
/// Checks of what an operator types: trajectory specs, goals and the launch variables the
/// launcher knows (law, rate_hz, ...). Shared by mrac-launch and mrac-move. Set-up code only.
/// Error texts name the value and the allowed range; callers prefix the option or YAML key.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mrac/common/error.hpp"
#include "mrac/msg/wire.hpp"

namespace mrac::launch {

inline constexpr std::size_t kJointCount = wire::kJointCount;
inline constexpr double kMaxSinePeriod_s = 3600.0;
inline constexpr double kMaxSineAmplitude_deg = 180.0;
/// The paper's sinusoid amplitude, q_i(t) = 30 sin(2 pi t / T) deg (eq. 19).
inline constexpr double kPaperSineAmplitude_deg = 30.0;

/// `T=<s>[,A=<deg>]`: the period and the optional amplitude of the paper's sinusoid.
struct SineArgs {
  double period_s = 20.0;
  std::optional<double> amplitude_deg;  ///< absent: the consumer's default
};

/// `hold` or `sine:T=<s>[,A=<deg>]`.
struct TrajectoryArg {
  enum class Kind { kHold, kSine };
  Kind kind = Kind::kHold;
  SineArgs sine;
};

/// A finite decimal number spanning the whole text ("nan", "inf", "1x" are errors).
Result<double> parse_number(std::string_view text);
/// A whole number spanning the whole text, in [min, max].
Result<std::int64_t> parse_integer(std::string_view text, std::int64_t min, std::int64_t max);
/// `T=<s>[,A=<deg>]` with T in (0, 3600] s and A in [0, 180] deg, keys in any order.
Result<SineArgs> parse_sine_args(std::string_view text);
/// `hold` | `sine:T=<s>[,A=<deg>]`.
Result<TrajectoryArg> parse_trajectory(std::string_view text);
/// `d1,d2,d3,d4`: exactly four finite numbers (degrees).
Result<std::array<double, kJointCount>> parse_goal_deg(std::string_view text);

/// Checks `value` of a launch variable the launcher knows (law, trajectory, duration_s,
/// rate_hz, lockstep, domain, can_port_sim, can_port_gw, log_level, out); any other
/// variable is accepted as it is.
Result<void> check_variable(std::string_view name, std::string_view value);

/// One line per known variable with its allowed values, for --help and docs.
std::vector<std::string> known_variables();

}  // namespace mrac::launch
