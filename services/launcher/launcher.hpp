#pragma once
// The launcher node: configure (load the launch file, apply and check overrides, resolve
// executables) -> run (start every child, supervise, restart, stop all by PID) -> summary.
#include <sys/types.h>

#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "mrac/common/error.hpp"
#include "mrac/launch/launch_file.hpp"
#include "mrac/launch/run_summary.hpp"

namespace mrac::launcher {

struct LauncherOptions {
  std::string launch_file;
  /// Variable overrides from the command line: {option, variable, value}, e.g.
  /// {"--law", "law", "pid"}. `--set NAME=VALUE` gives {"--set", NAME, VALUE}.
  struct Override {
    std::string option;
    std::string variable;
    std::string value;
  };
  std::vector<Override> overrides;
  std::string root;                 // "" = found from the executable
  std::optional<double> timeout_s;  // wall-clock bound; 0 = none; unset: 3 x duration + 120
  double stop_grace_s = 5.0;        // SIGTERM -> SIGKILL
  bool no_rt = false;               // ignore cpu and priority
  std::string host;                 // --host: this host's share of a deployment file
  // DDS Security (docs/security.md): --secure DIR and --protection come as the overrides of the
  // variables `secure` and `protection`, which a launch file may also set.
  std::vector<std::string> argv;  // mrac-launch's own command line, for what_to_run_where
};

/// Exit codes of mrac-launch.
inline constexpr int kExitOk = 0;
inline constexpr int kExitChildFailed = 1;
inline constexpr int kExitBadConfig = 2;
inline constexpr int kExitTimeout = 3;

class Launcher {
 public:
  /// Everything that can be checked before a process starts; errors are configuration
  /// errors naming the option or the file and key.
  static Result<std::unique_ptr<Launcher>> configure(const LauncherOptions& options);

  /// For a deployment file without --host: what to run where (the launcher runs nothing).
  const std::string& hosts_plan() const { return hosts_plan_; }
  /// Writes the generated DDS profiles (deployment files with --host) under <out>/dds.
  Result<void> write_generated() const;
  /// Every executable exists and is executable (not checked by --dry-run).
  Result<void> check_executables() const;
  /// The command of every process, one per line (for --dry-run).
  void print_plan(std::FILE* out) const;
  /// Where logs and the summary go (absolute).
  const std::string& out_dir() const { return out_dir_; }

  /// Starts every process and supervises them until the run ends; returns the exit code.
  /// Needs logging set up (launch.log) and the stop handlers installed.
  int run();

 private:
  struct Child {
    launch::ProcessSpec spec;
    launch::ProcessCommand command;  // exec resolved to an absolute path
    std::string log_path;
    launch::ProcessRun record;
    pid_t pid = -1;                             // -1 while not running
    std::optional<std::int64_t> restart_at_ns;  // monotonic; a restart is pending
    bool killed_by_launcher = false;            // SIGKILLed after the stop grace
  };

  explicit Launcher(LauncherOptions options) : options_(std::move(options)) {}

  void start(Child& child, std::int64_t now_ns);
  void reap(bool stopping, std::int64_t now_ns);
  void on_exit(Child& child, int status, bool stopping, std::int64_t now_ns);
  void stop_all(int signal_number);
  bool any_running() const;
  bool any_pending_restart() const;
  int finish(std::int64_t start_ns);

  LauncherOptions options_;
  std::string launch_file_;
  std::string out_dir_;
  std::string logs_dir_;
  std::int64_t timeout_ns_ = 0;  // 0: no bound
  bool lockstep_ = false;        // variable lockstep is true: no SCHED_FIFO
  std::int64_t run_start_ns_ = 0;
  std::vector<Child> children_;
  std::vector<std::pair<std::string, std::string>> generated_;  // path, text: written by run()
  std::string hosts_plan_;
  std::string end_reason_;
  bool run_complete_ = false;
  bool timed_out_ = false;
  int stop_signal_sent_ = 0;
};

}  // namespace mrac::launcher
