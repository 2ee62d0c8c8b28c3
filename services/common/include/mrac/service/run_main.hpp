#pragma once
/// The skeleton of every main.cpp: one run_main() that owns the set-up every executable shares
/// (the CLI with the common options, parsing, logging, the exit codes of exit_codes.hpp and the
/// guard against exceptions), so that a main.cpp holds only its own options and wiring:
///
///   mrac::service::Outcome run(mrac::service::Main& main) {
///     main.app.add_option("--robot", robot, "Robot YAML");
///     if (const auto code = main.start()) {  // --help, a usage error, no log file, no root
///       return *code;
///     }
///     auto arm = config::load_arm_model_file(...);
///     if (!arm) {
///       return service::bad_input(arm.error());  // reported, exit 2
///     }
///     ...
///     return node.run();
///   }
///   int main(int argc, char** argv) {
///     return mrac::service::run_main({.program = "mrac-x", .about = "mrac-x: ..."}, argc, argv,
///                                    run);
///   }
#include <CLI/CLI.hpp>
#include <expected>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include "mrac/common/error.hpp"
#include "mrac/rt/rt_options.hpp"
#include "mrac/service/exit_codes.hpp"
#include "mrac/service/options.hpp"

namespace mrac::service {

/// How a program starts its logging in Main::start().
enum class Logging {
  kService,  ///< spdlog to stderr and --log-file, named after the process (init_logging())
  kTool,     ///< stderr copied to --log-file (init_tool_logging(), start_tool_log())
  kNone,     ///< the program sets up its own
};

/// How run_main() reports an Exit.
enum class Report {
  kLog,     ///< spdlog::error("{message}")
  kStderr,  ///< "program: message" on stderr
};

/// What sets one executable apart in the skeleton.
struct MainSpec {
  const char* program;           ///< "mrac-gateway": messages, --version, the default process name
  const char* about;             ///< the first line of --help
  bool common_options = true;    ///< --root, --domain, --dds-profile, --log-file, ... (options.hpp)
  bool rt_options = false;       ///< --fifo-priority, --cpus, --mlock (rt_cli.hpp)
  bool log_file_option = false;  ///< only --log-file, for a tool without the common options
  Logging logging = Logging::kService;
  Report report = Report::kLog;
  const char* log_level = "info";                   ///< the default --log-level
  std::initializer_list<OptionAlias> aliases = {};  ///< old option spellings (parse_cli())
};

/// An early end of main: the exit code and the message run_main() reports.
struct Exit {
  int code = kExitFailure;
  std::string message;
};

/// What a main body returns: the exit code, or an Exit to report.
using Outcome = std::expected<int, Exit>;

/// Bad input (exit 2): a refused file or argument, found before anything started.
std::unexpected<Exit> bad_input(const Error& error);
std::unexpected<Exit> bad_input(std::string message);
/// A runtime failure (exit 1).
std::unexpected<Exit> failure(const Error& error);
std::unexpected<Exit> failure(std::string message);

/// The executable's command line and shared options, made by run_main() from its MainSpec.
class Main {
 public:
  Main(const MainSpec& spec, int argc, char** argv);

  CLI::App app;
  CommonOptions common;  ///< bound when spec.common_options
  rt::RtOptions rt;      ///< bound when spec.rt_options
  std::string log_file;  ///< bound when spec.log_file_option

  const MainSpec& spec() const { return spec_; }
  /// The command line as given (before the aliases are rewritten).
  std::vector<std::string> argv() const { return {argv_, argv_ + argc_}; }

  /// Parses argv (parse_cli()) once: 0 after --help or --version, 2 after a usage error, or
  /// nullopt to go on.
  std::optional<int> parse();
  /// parse() if not done yet, then the logging of spec.logging named `process` ("" = the
  /// program): 1 when the log file cannot be opened; then, with the common options, the root
  /// and the DDS profile: 2 (reported) when --root has no deploy/ or --dds-profile is no file.
  /// The exit code when main must return now, or nullopt.
  std::optional<int> start(const std::string& process = "");
  /// The root and the DDS profile that start() checked (with the common options only).
  const ResolvedPaths& paths() const { return *paths_; }

 private:
  MainSpec spec_;
  int argc_;
  char** argv_;
  bool parsed_ = false;
  std::optional<ResolvedPaths> paths_;
};

/// Reports `exit` as `spec.report` says and returns its code.
int report_exit(const MainSpec& spec, const Exit& exit);

/// The body of a main: adds its options to `main.app`, calls main.start(), then does its work.
using MainBody = Outcome (*)(Main& main);

/// Runs `body` on a Main made from `spec` and returns the exit code. An Exit is reported as
/// `spec.report` says; an exception escaping the body is one message naming the program, as in
/// guarded_main(), and exit 1.
int run_main(const MainSpec& spec, int argc, char** argv, MainBody body) noexcept;

}  // namespace mrac::service
