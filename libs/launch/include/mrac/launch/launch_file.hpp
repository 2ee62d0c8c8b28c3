#pragma once
/// The launch file (deploy/launch/*.yaml): default variables and the processes to start.
/// Schema and semantics: docs/operations.md. Set-up code only.
#include <optional>
#include <string>
#include <vector>

#include "mrac/common/error.hpp"
#include "mrac/launch/deployment.hpp"
#include "mrac/launch/variables.hpp"

namespace mrac::launch {

enum class RestartMode { kNever, kOnFailure };

struct RestartPolicy {
  RestartMode mode = RestartMode::kNever;
  int max_restarts = 3;         ///< restarts allowed over the whole run (on-failure)
  double backoff_s = 0.5;       ///< delay before the first restart
  double backoff_max_s = 10.0;  ///< the delay doubles with every restart, up to this
};

/// Seconds to wait before the next restart when `restarts_done` restarts already happened,
/// or nullopt when the policy allows no more.
std::optional<double> restart_delay_s(const RestartPolicy& policy, int restarts_done);

struct ProcessSpec {
  std::string name;               ///< unique; names the log file <out>/logs/<name>.log
  std::string exec;               ///< absolute path, or a file next to mrac-launch
  std::vector<std::string> args;  ///< argv[1..], with ${var} references
  std::vector<int> cpus;          ///< CPU affinity; empty: inherited
  int priority = 0;               ///< SCHED_FIFO priority 1-99; 0: normal scheduling
  RestartPolicy restart;
  bool ends_run = false;  ///< when it exits 0, the run is complete
  /// `standby: true` on a joint controller (mrac-joint with --joint N): the launcher also
  /// starts "<name>-backup", the same command with --backup (docs/operations.md, standby).
  bool standby = false;
  /// `warm_start: FILE` (and `warm_start_fallback`) on a joint controller: its args end in
  /// --warm-start FILE (docs/operations.md, warm start).
  bool warm_start = false;
  /// Appended to `args` on every restart, not the first start (a later option wins).
  std::vector<std::string> restart_args;
  /// The make-pki role of its DDS identity under `mrac-launch --secure` (docs/security.md);
  /// "" = the name with '-' as '_' ("joint1-backup" -> "joint1_backup").
  std::string security_role;
  std::string where;  ///< "<file>: processes[i]", for messages
};

struct LaunchFile {
  std::string source;  ///< the file name used in messages
  Variables defaults;
  std::vector<ProcessSpec> processes;
  /// The hosts and their processes (deployment.hpp); nullopt: every process on this host.
  std::optional<Deployment> deployment;
  /// Joints (1-4) whose controller has a standby, ascending; the launcher passes them to the
  /// gateway and the supervisor as ${standby_flag} (derive_variables()).
  std::vector<int> standby_joints;
};

/// Variables the launcher sets itself; a launch file may not define them. (`dds_profile` is
/// the launch file's on one host; a deployment file's are generated per process.)
inline constexpr const char* kReservedVariables[] = {"root",         "bin",  "lockstep_flag",
                                                     "host",         "host_address",
                                                     "standby_flag"};

Result<LaunchFile> load_launch_file(const std::string& path);
Result<LaunchFile> parse_launch_file(const std::string& text, const std::string& source);

/// One process's command with every ${var} substituted and empty arguments dropped.
struct ProcessCommand {
  std::string exec;
  std::vector<std::string> args;
  std::vector<std::string> restart_args;  ///< appended to args on a restart
};
Result<ProcessCommand> expand_command(const ProcessSpec& process, const Variables& variables);

}  // namespace mrac::launch
