#pragma once
/// Test helper: a tshark capture on the loopback interface while a test runs, for checks of
/// what really went on the wire. Tests skip where tshark is missing (deploy/test.sh installs it).
#include <cstdint>
#include <optional>
#include <string>

#include "process.hpp"

namespace mrac::test {

bool tshark_installed();

/// How often `what` occurs in `text`.
std::size_t occurrences(const std::string& text, const std::string& what);

class LoopbackCapture {
 public:
  /// Starts tshark on lo with the capture filter `filter` and waits (bounded) until it really
  /// captures: tshark prints "Capturing on" before dumpcap sees packets, so the helper sends
  /// probe datagrams to `probe_port`, which `filter` must pass, until one shows up.
  /// nullopt with `error` set when tshark fails or never captures.
  static std::optional<LoopbackCapture> start(const std::string& dir, const std::string& filter,
                                              std::uint16_t probe_port, std::string& error);
  /// Lets dumpcap write the last packets, stops tshark (SIGINT, then by PID); the pcap file.
  std::string stop();
  /// The pcap dissected by `tshark -r` with `extra_args` (bounded); exit code and output.
  RunResult read(const std::vector<std::string>& extra_args, const std::string& log_name) const;

 private:
  LoopbackCapture(ChildProcess process, std::string dir)
      : process_(std::move(process)), dir_(std::move(dir)) {}
  ChildProcess process_;
  std::string dir_;
};

}  // namespace mrac::test
