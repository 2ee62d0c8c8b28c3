#pragma once
/// The whole system over namespace hosts: one mrac-launch per host of a deployment file
/// (deploy/launch/multihost*.yaml), each `--host NAME` inside that host's namespace, all on one
/// DDS domain; tools run inside any host with that host's generated profile.
#include <chrono>
#include <map>
#include <string>
#include <vector>

#include "netns_lab.hpp"
#include "process.hpp"

namespace mrac::test {

struct MultihostOptions {
  std::string name;         ///< scratch folder name
  std::string launch_file;  ///< absolute, or relative to the source tree (deploy/launch/...)
  std::vector<std::string> launch_args;  ///< e.g. {"--law", "mrac", "--duration", "20"}
  unsigned salt = 0;
  std::string robot = "deploy/robots/arm4_ideal.yaml";
};

class MultihostRun {
 public:
  /// Starts every host's share; the file's host i (in file order) is the lab's host i + 1
  /// and must have its address (the shipped files use the lab's 10.77.14.0/24).
  MultihostRun(const NetnsLab& lab, const MultihostOptions& options);
  ~MultihostRun();  // stops every launcher that still runs (SIGTERM, then SIGKILL), by PID
  MultihostRun(const MultihostRun&) = delete;
  MultihostRun& operator=(const MultihostRun&) = delete;

  const std::vector<std::string>& hosts() const { return hosts_; }
  /// 1-based lab index of a host of the file.
  int index(const std::string& host) const;
  ChildProcess& launcher(const std::string& host) { return launchers_.at(host); }
  /// The output folder of one host's mrac-launch (logs, dds/, recording on the recorder's host).
  std::string out(const std::string& host) const { return out_ + "/" + host; }
  const std::string& out() const { return out_; }
  unsigned domain() const { return domain_; }
  /// A DDS tool from build/bin run inside `host` with its profile and this run's domain.
  RunResult tool(const std::string& host, const std::string& name, std::vector<std::string> args,
                 std::chrono::milliseconds timeout) const;
  /// Polls `mrac-monitor --once` on `host` until `safety: <state>` or the timeout.
  bool wait_for_safety(const std::string& host, const std::string& state,
                       std::chrono::seconds timeout) const;
  /// Stops every launcher (SIGTERM, bounded); their exit codes by host.
  std::map<std::string, int> stop_all();
  /// Every launcher's stdout and launch.log, for failure messages.
  std::string logs() const;

 private:
  const NetnsLab& lab_;
  std::string out_;
  unsigned domain_;
  std::vector<std::string> hosts_;
  std::map<std::string, std::string> first_process_;
  std::map<std::string, ChildProcess> launchers_;
};

/// The numeric field `"key": value` inside the JSON object `"object": {...}` of `json`.
std::optional<double> json_nested_number(const std::string& json, const std::string& object,
                                         const std::string& key);

}  // namespace mrac::test
