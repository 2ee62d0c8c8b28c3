#pragma once
/// Logging set-up for services (spdlog). Never call a logger from a hot path.
#include <string>

#include "mrac/common/error.hpp"

namespace mrac {

/// Logs to stderr, and also to `log_file` when it is not empty (its folder is created).
/// `level` is one of trace, debug, info, warn, error.
Result<void> setup_logging(const std::string& process_name, const std::string& log_file,
                           const std::string& level = "info");

}  // namespace mrac
