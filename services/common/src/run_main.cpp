#include "mrac/service/run_main.hpp"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <system_error>
#include <utility>

#include "mrac/service/rt_cli.hpp"
#include "mrac/service/tool_log.hpp"

namespace mrac::service {

std::unexpected<Exit> bad_input(const Error& error) { return bad_input(error.message); }
std::unexpected<Exit> bad_input(std::string message) {
  return std::unexpected(Exit{kExitBadInput, std::move(message)});
}
std::unexpected<Exit> failure(const Error& error) { return failure(error.message); }
std::unexpected<Exit> failure(std::string message) {
  return std::unexpected(Exit{kExitFailure, std::move(message)});
}

Main::Main(const MainSpec& spec, int argc, char** argv)
    : app(spec.about), spec_(spec), argc_(argc), argv_(argv) {
  common.log_level = spec.log_level;
  if (spec.common_options) {
    add_common_options(app, common);
  }
  if (spec.rt_options) {
    add_rt_options(app, rt);
  }
}

std::optional<int> Main::parse() {
  if (parsed_) {
    return std::nullopt;
  }
  parsed_ = true;
  if (spec_.log_file_option) {
    add_log_file_option(app, log_file);  // last in --help, after the program's own options
  }
  const int code = parse_cli(app, argc_, argv_, spec_.aliases);
  return code >= 0 ? std::optional<int>(code) : std::nullopt;
}

std::optional<int> Main::start(const std::string& process) {
  if (auto code = parse()) {
    return code;
  }
  const std::string name = process.empty() ? std::string(spec_.program) : process;
  int code = -1;
  switch (spec_.logging) {
    case Logging::kService:
      code = init_logging(name, common);
      break;
    case Logging::kTool:
      code =
          spec_.common_options ? init_tool_logging(name, common) : start_tool_log(name, log_file);
      break;
    case Logging::kNone:
      break;
  }
  if (code >= 0) {
    return code;
  }
  if (!spec_.common_options) {
    return std::nullopt;
  }
  // What every participant reads, checked before anything starts (a bad input, exit 2).
  auto paths = resolve_paths(common);
  if (!paths) {
    return report_exit(spec_, {kExitBadInput, paths.error().message});
  }
  std::error_code error;
  if (!std::filesystem::is_regular_file(paths->dds_profile, error)) {
    return report_exit(
        spec_, {kExitBadInput, "--dds-profile " + paths->dds_profile.string() + ": no such file"});
  }
  paths_ = std::move(*paths);
  return std::nullopt;
}

int report_exit(const MainSpec& spec, const Exit& exit) {
  if (spec.report == Report::kLog) {
    spdlog::error("{}", exit.message);
  } else {
    std::fprintf(stderr, "%s: %s\n", spec.program, exit.message.c_str());
  }
  return exit.code;
}

int run_main(const MainSpec& spec, int argc, char** argv, MainBody body) noexcept {
  try {
    Main main(spec, argc, argv);
    const Outcome outcome = body(main);
    if (outcome) {
      return *outcome;
    }
    return report_exit(spec, outcome.error());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: fatal: uncaught exception: %s\n", spec.program, e.what());
  } catch (...) {
    std::fprintf(stderr, "%s: fatal: uncaught exception of unknown type\n", spec.program);
  }
  std::fflush(stderr);
  return kExitFailure;
}

}  // namespace mrac::service
