#pragma once
/// Test helper: start a real process, wait for it with a bound, stop it by PID.
#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace mrac::test {

class ChildProcess {
 public:
  /// Starts `argv[0]` with `argv`; stdout and stderr go to `log_path` (appended).
  static ChildProcess start(const std::vector<std::string>& argv, const std::string& log_path);
  /// Starts `argv[0]` with `argv`; stdout to `out_path` and stderr to `err_path` (both truncated).
  static ChildProcess start_split(const std::vector<std::string>& argv,
                                  const std::string& out_path, const std::string& err_path);
  ~ChildProcess();  // SIGKILLs the child if it still runs
  ChildProcess(ChildProcess&& other) noexcept;
  ChildProcess& operator=(ChildProcess&&) = delete;
  ChildProcess(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  /// Waits up to `timeout`; the exit code (128 + signal when killed), or nullopt on timeout.
  std::optional<int> wait_for(std::chrono::milliseconds timeout);
  /// Sends `signal_number` to the child's PID.
  void signal(int signal_number) const;
  /// SIGTERM, then SIGKILL after `grace`; returns the exit code.
  int stop(std::chrono::milliseconds grace = std::chrono::milliseconds(3000));
  bool running();

 private:
  explicit ChildProcess(pid_t pid) : pid_(pid) {}
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
};

/// Runs a command to completion (bounded); returns exit code and combined output.
struct RunResult {
  int exit_code = -1;
  std::string output;
};
RunResult run(const std::vector<std::string>& argv, std::chrono::milliseconds timeout,
              const std::string& log_path);

/// The path of an executable in the build's bin folder.
std::string bin_path(const std::string& name);

/// Runs the tool `name` from the bin folder with `--domain <domain>` appended to `args`
/// (bounded); its output also goes to `<log_dir>/<name>.log`.
RunResult run_tool(const std::string& name, std::vector<std::string> args, unsigned domain,
                   const std::string& log_dir, std::chrono::milliseconds timeout);

/// The mrac-launch command line of a whole-system test run: `launch_file` on `domain`, output
/// in `out`, the CAN-ETH ports `port` (simulator) and `port + 1` (gateway), the robot YAML
/// `robot` (relative to the source tree), then `extra`.
std::vector<std::string> launch_argv(const std::string& launch_file, unsigned domain,
                                     const std::string& out, unsigned port,
                                     const std::string& robot,
                                     const std::vector<std::string>& extra);

/// Reads a whole file ("" if missing).
std::string read_file(const std::string& path);

/// A per-test scratch folder under the build tree's test output.
std::string scratch_dir(const std::string& test_name);

/// A DDS domain id unique to this test process, so that tests can run side by side.
unsigned test_domain_id(unsigned salt = 0);

}  // namespace mrac::test
