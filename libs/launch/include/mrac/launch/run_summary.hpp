#pragma once
/// What a launch run did, written to <out>/launch_summary.json. Set-up code only.
#include <string>
#include <string_view>
#include <vector>

#include "mrac/common/text.hpp"

namespace mrac::launch {

/// How one started process ended.
struct ProcessExit {
  int pid = 0;
  int exit_code = -1;        ///< its exit status, or -1 when a signal ended it
  int signal = 0;            ///< the signal that ended it; 0 when it exited
  bool during_stop = false;  ///< it ended while the launcher was stopping the run
  /// The shell's convention: the exit status, or 128 + signal.
  int shell_code() const { return signal != 0 ? 128 + signal : exit_code; }
};

/// One launch-file process over the whole run (every restart included).
struct ProcessRun {
  std::string name;
  std::string exec;
  std::vector<std::string> args;
  std::vector<int> pids;           ///< one per start, in order
  std::vector<ProcessExit> exits;  ///< one per reaped start, in order
  int restarts = 0;
  std::string failure;  ///< empty when it never failed, else why
};

struct RunSummary {
  std::string launch_file;
  std::string out_dir;
  std::string end_reason;  ///< e.g. "complete: planner exited 0", "signal SIGTERM"
  int exit_code = 0;       ///< the launcher's own exit code
  double wall_time_s = 0.0;
  std::vector<ProcessRun> processes;
};

/// The summary as a JSON document (one object; see docs/operations.md).
std::string to_json(const RunSummary& summary);

}  // namespace mrac::launch
