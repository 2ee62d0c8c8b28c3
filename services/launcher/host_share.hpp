#pragma once
// The share of a deployment (launch file with `hosts`) that one mrac-launch runs: the host's
// processes with their generated DDS profiles, its discovery servers, and, without --host, the
// text that tells the operator what to run where.
#include <string>
#include <vector>

#include "mrac/common/error.hpp"
#include "mrac/launch/launch_file.hpp"

namespace mrac::launcher {

/// One generated file: where it goes and what it holds.
struct GeneratedFile {
  std::string path;
  std::string text;
};

struct HostShare {
  std::string host;                            ///< "" for a launch file without hosts
  std::string address;                         ///< the host's address ("" without hosts)
  std::vector<launch::ProcessSpec> processes;  ///< of this host, in file order
  /// Per process (same order): the DDS profile to pass as ${dds_profile}.
  std::vector<std::string> profiles;
  std::vector<GeneratedFile> files;  ///< to write before the first start
};

/// The share of `host` (the whole file, with the loopback profile, when it has no hosts).
/// Errors: --host for a file without hosts, an unknown host, an unreadable loopback profile.
Result<HostShare> host_share(const launch::LaunchFile& file, const std::string& host,
                             const std::string& root, const std::string& out_dir);

/// For a file with hosts and no --host: one line per host with its processes and the
/// command to run there (`argv` is mrac-launch's own command line).
std::string what_to_run_where(const launch::LaunchFile& file, const std::vector<std::string>& argv);

/// The processes `fast-discovery-server` of the deployment's servers on `host` (empty when
/// none): exec resolved from PATH, args -i <index> -x <generated profile>, restart never.
Result<std::vector<launch::ProcessSpec>> discovery_servers(const launch::LaunchFile& file,
                                                           const std::string& host,
                                                           const std::string& out_dir,
                                                           std::vector<GeneratedFile>& files);

}  // namespace mrac::launcher
