#pragma once
/// CLI11 validators for floating-point options. CLI::Range lets NaN through (both of its
/// comparisons are false), so every double option uses these instead; they refuse NaN and
/// ±inf first. CLI11 puts the option in front of the message, e.g.
///   --following-error-deg: 'nan' is not a finite number
///   --rate: 9000 is out of range [1, 5000]
/// Set-up code only.
#include <CLI/CLI.hpp>

namespace mrac::service {

/// A finite number in [min, max].
CLI::Validator finite_range(double min, double max);

/// Any finite number, for options without a natural bound.
CLI::Validator finite();

/// Every tool's `--rate`: [kMinControlRate_hz, kMaxControlRate_hz] (mrac/common/rates.hpp).
CLI::Validator control_rate();

}  // namespace mrac::service
