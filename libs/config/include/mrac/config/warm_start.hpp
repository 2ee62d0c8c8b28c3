#pragma once
/// A joint controller's warm-start file: the adapted state of its law (control::AdaptedState)
/// with the joint and law it belongs to. mrac-joint writes it with --save-state and starts from
/// it with --warm-start (docs/operations.md, "Warm start"). Set-up code only.
#include <cstdint>
#include <string>

#include "mrac/common/error.hpp"
#include "mrac/control/adapted_state.hpp"
#include "mrac/control/joint_law.hpp"

namespace mrac::config {

/// The first line's `format:` value; a file of another format is refused.
inline constexpr const char* kWarmStartFormat = "mrac-warm-start-1";

struct WarmStartRecord {
  int joint_id = 0;  ///< 1-4
  control::LawId law = control::LawId::kMrac;
  std::int64_t saved_ns = 0;  ///< CLOCK_REALTIME when the state was taken
  control::AdaptedState state;
};

/// The file's YAML text; numbers with 17 significant digits (an exact round trip).
std::string format_warm_start(const WarmStartRecord& record);
/// Parses and range-checks a file's text (unknown or missing keys, NaN, the wrong format are
/// errors naming `source` and the key).
Result<WarmStartRecord> parse_warm_start(const std::string& text, const std::string& source);
Result<WarmStartRecord> load_warm_start_file(const std::string& path);

/// Whether `record` may start joint `joint_id`'s `law`: the same joint, the same law, and a
/// state law.check_adapted_state() accepts. The error names `source` and the mismatch.
Result<void> check_warm_start(const WarmStartRecord& record, int joint_id,
                              const control::JointLaw& law, const std::string& source);

}  // namespace mrac::config
