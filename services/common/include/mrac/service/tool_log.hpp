#pragma once
/// `--log-file` for the standalone tools (mrac-experiment, mrac-report, mrac-move, ...): what a
/// tool writes to stderr (its messages, spdlog's lines, a child's stderr) goes to stderr as
/// before and is copied to the file. The services log through spdlog's file sink instead
/// (options.hpp); the option and its meaning are the same (docs/operations.md).
#include <CLI/CLI.hpp>
#include <string>

#include "mrac/service/options.hpp"

namespace mrac::service {

/// Adds `--log-file FILE` ("" = stderr only) for a tool without the common options.
void add_log_file_option(CLI::App& app, std::string& log_file);

/// From here on, copies stderr to `log_file` (truncated; its folder is created) until the
/// process exits; "" does nothing. Returns 1 after printing why the file cannot be opened
/// (`program: cannot open log file ...`), or -1 to go on. Call it once, after parse_cli().
/// Lines written just before a crash may be missing from the file.
int start_tool_log(const std::string& program, const std::string& log_file);

/// init_logging() for a tool with the common options: spdlog to stderr at `--log-level`, and
/// stderr copied to `--log-file` by start_tool_log(). Returns the exit code (1) or -1.
int init_tool_logging(const std::string& program, const CommonOptions& options);

}  // namespace mrac::service
