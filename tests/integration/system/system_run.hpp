#pragma once
/// Runs the whole system with mrac-launch for a test, on its own DDS domain and CAN-ETH ports,
/// and reads back what it wrote (recording CSVs, gateway statistics, launch summary).
#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "process.hpp"

namespace mrac::test {

struct SystemOptions {
  std::string name;                      ///< scratch folder name
  std::vector<std::string> launch_args;  ///< e.g. {"--law", "mrac", "--duration", "20"}
  unsigned salt = 0;                     ///< separates domains/ports of tests in one process
  /// The arm these mechanics tests run on: the ideal arm, on which their bounds were set. The
  /// calibrated arm (deploy/robots/arm4.yaml, the default of every tool) is the experiment's;
  /// on it the paper's MRAC moves joint 4 by 8.6 deg during a controller kill (bound 8) and
  /// mrac_dr ends a move 0.38 deg off (bound 0.1): docs/experiment.md.
  std::string robot = "deploy/robots/arm4_ideal.yaml";
  std::string launch_file = {};  ///< empty: deploy/launch/sim.yaml
};

class SystemRun {
 public:
  explicit SystemRun(const SystemOptions& options);
  ChildProcess& launcher() { return launcher_; }
  const std::string& out() const { return out_; }
  unsigned domain() const { return domain_; }
  /// A DDS tool from build/bin with this run's domain appended to `args`.
  RunResult tool(const std::string& name, std::vector<std::string> args,
                 std::chrono::milliseconds timeout) const;
  /// Polls mrac-monitor --once until `safety: <state>` or the timeout.
  bool wait_for_safety(const std::string& state, std::chrono::seconds timeout) const;
  std::string launch_log() const;

 private:
  std::string out_;
  unsigned domain_;
  ChildProcess launcher_;
};

/// A numeric field `"key": value` of a flat JSON file (nullopt when absent).
std::optional<double> json_number(const std::string& json, const std::string& key);

/// Rows of a recorded topic CSV, as column name -> value.
std::vector<std::map<std::string, double>> read_csv(const std::string& path);

}  // namespace mrac::test
