#pragma once
// fork + exec of one launch-file process, with its log, affinity and SCHED_FIFO priority
// applied in the child between fork and exec.
#include <sys/types.h>

#include <string>
#include <vector>

#include "mrac/common/error.hpp"

namespace mrac::launcher {

struct SpawnRequest {
  std::string name;
  std::string exec;               // absolute path
  std::vector<std::string> args;  // argv[1..]
  std::string log_path;           // stdout and stderr go here
  bool truncate_log = false;      // the first start of a run truncates, restarts append
  int start_number = 1;           // 1 for the first start, 2 for the first restart, ...
  std::vector<int> cpus;          // empty: inherited affinity
  int priority = 0;               // SCHED_FIFO 1-99; 0: normal scheduling
};

struct Spawned {
  pid_t pid = -1;
  // What the child reported before exec: refused affinity or priority (it still runs),
  // and an exec failure (it exits 127).
  std::vector<std::string> warnings;
  std::string exec_error;
};

/// Starts the child; fails only when fork or the log file fail. The child is in its own
/// process group, gets SIGTERM if the launcher dies, and has stdin on /dev/null.
Result<Spawned> spawn(const SpawnRequest& request);

}  // namespace mrac::launcher
