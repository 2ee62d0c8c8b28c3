#pragma once
/// A whole-system run for fault tests: mrac-launch on its own DDS domain and CAN-ETH ports,
/// the PIDs of its children, the recording as rows, and the FAULT_MEASURE report lines.
#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "process.hpp"

namespace mrac::test {

using Row = std::map<std::string, double>;

struct FaultRunOptions {
  FaultRunOptions() = default;
  FaultRunOptions(std::string case_name, std::vector<std::string> args, unsigned run_salt,
                  bool planner_may_end_run = true)
      : name(std::move(case_name)),
        launch_args(std::move(args)),
        salt(run_salt),
        planner_ends_run(planner_may_end_run) {}
  std::string name;                       ///< scratch folder and case name
  std::vector<std::string> launch_args;   ///< appended to the mrac-launch command line
  unsigned salt = 0;                      ///< separates domains and ports
  bool planner_ends_run = true;           ///< false: a dead planner does not end the run
  std::vector<std::string> arm_sim_args;  ///< extra mrac-arm-sim options (fault injection)
  std::vector<std::string> restart;       ///< processes given `restart: on-failure`
  std::vector<std::string> standby;       ///< joint processes given `standby: true`
  /// Standby joints keep sim.yaml's `restart` and rejoin: a restarted primary warm-starts from
  /// its backup's saved state and shadows it for `rejoin_sync_s` before taking over.
  bool rejoin = false;
  double rejoin_sync_s = 2.0;
  /// Extra launch-file lines, each put right after `  - name: <process>` (e.g. warm_start).
  std::vector<std::pair<std::string, std::string>> process_lines;
  /// The arm these mechanics tests run on: the ideal arm, on which their bounds were set. The
  /// calibrated arm (deploy/robots/arm4.yaml, the default of every tool) is the experiment's;
  /// on it the paper's MRAC moves joint 4 by 8.6 deg during a controller kill (bound 8) and
  /// mrac_dr ends a move 0.38 deg off (bound 0.1): docs/experiment.md.
  std::string robot = "deploy/robots/arm4_ideal.yaml";
};

class FaultRun {
 public:
  explicit FaultRun(const FaultRunOptions& options);
  ChildProcess& launcher() { return launcher_; }
  const std::string& out() const { return out_; }
  unsigned domain() const { return domain_; }

  /// PID of the latest start of a launch-file process (from its log), or -1.
  pid_t pid(const std::string& process) const;
  /// How many times the launcher started `process`.
  int starts(const std::string& process) const;
  /// Waits until the recording holds a SafetyState with `state` (0 INIT ... 5 FAULT) whose
  /// stamp is at or after `after_ns`.
  bool wait_for_state(int state, std::chrono::seconds timeout, std::int64_t after_ns = 0) const;
  /// SIGTERMs the launcher and waits for it; the recorder then has flushed everything.
  std::optional<int> finish();

  /// A tool from the bin folder with this run's domain appended.
  RunResult tool(const std::string& name, std::vector<std::string> args,
                 std::chrono::milliseconds timeout) const;
  std::vector<Row> rows(const std::string& topic) const;
  std::string log(const std::string& process) const;

 private:
  /// Destroyed after `launcher_`: removes the Fast DDS SHM files of the participants this run
  /// killed (and of any other dead one; never a live process's), as mrac-launch does on exit.
  struct ShmCleanupOnExit {
    ShmCleanupOnExit() = default;
    ShmCleanupOnExit(const ShmCleanupOnExit&) = delete;
    ShmCleanupOnExit& operator=(const ShmCleanupOnExit&) = delete;
    ~ShmCleanupOnExit();
  };
  ShmCleanupOnExit shm_cleanup_;
  std::string out_;
  unsigned domain_;
  ChildProcess launcher_;
};

/// Prints `FAULT_MEASURE <case> <what> <value_ms>` (tools/fault_report.sh collects these).
void report_ms(const std::string& fault_case, const std::string& what, double value_ms);
/// Same line with a unit other than ms (cycles, count, deg).
void report(const std::string& fault_case, const std::string& what, double value,
            const std::string& unit);

/// The rows of one joint (1-4), in file order.
std::vector<Row> of_joint(const std::vector<Row>& rows, int joint_id);
/// A copy of the first row at or after `from_ns` (by `key`) for which `pred` holds.
template <class Pred>
std::optional<Row> first_after(const std::vector<Row>& rows, double from_ns, Pred pred,
                               const std::string& key = "receive_ns") {
  for (const auto& r : rows) {
    if (r.at(key) >= from_ns && pred(r)) {
      return r;
    }
  }
  return std::nullopt;
}

/// "Nothing lost": empty when the recording holds every sample from the first RUNNING up to
/// `until_ns` (receive time) — each joint's JointState seq from each gateway writer and the
/// SafetyState counter without a gap — and, with `expect_fault`, a FAULT SafetyState with a reason
/// code and text after `from_ns`. Otherwise a description of what is missing.
std::string recording_gaps(const FaultRun& run, double from_ns, double until_ns,
                           bool expect_fault = true);

/// CLOCK_REALTIME ns of an spdlog line `2026-12-13T13:54:01.655 ...` (UTC), or nullopt.
std::optional<std::int64_t> log_line_time_ns(const std::string& line);

}  // namespace mrac::test
