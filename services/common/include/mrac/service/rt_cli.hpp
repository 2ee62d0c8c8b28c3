#pragma once
/// Real-time options on every service's command line: --fifo-priority, --cpus, --mlock.
#include <CLI/CLI.hpp>

#include "mrac/rt/rt_options.hpp"

namespace mrac::service {

void add_rt_options(CLI::App& app, rt::RtOptions& options);

/// Applies them and logs one warning per refused option (never silently).
void apply_and_log_rt_options(const rt::RtOptions& options);

}  // namespace mrac::service
