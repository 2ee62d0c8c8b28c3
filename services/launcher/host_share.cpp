#include "host_share.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "mrac/launch/host_profile.hpp"

namespace mrac::launcher {
namespace {

Result<std::string> read_text(const std::string& path) {
  std::ifstream in(path);
  if (!in.good()) {
    return fail("cannot read the DDS profile '" + path + "'");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string host_names(const launch::Deployment& deployment) {
  std::string names;
  for (const auto& host : deployment.hosts) {
    names += (names.empty() ? "" : ", ") + host.name;
  }
  return names;
}

std::string find_in_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path != nullptr ? path : "/usr/bin:/bin");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const std::string candidate = dir + "/" + name;
    if (!dir.empty() && access(candidate.c_str(), X_OK) == 0) {
      return candidate;
    }
  }
  return "";
}

}  // namespace

Result<HostShare> host_share(const launch::LaunchFile& file, const std::string& host,
                             const std::string& root, const std::string& out_dir) {
  HostShare share;
  const std::string loopback = root + "/deploy/dds/loopback.xml";
  if (!file.deployment) {
    if (!host.empty()) {
      return fail("--host '" + host + "': " + file.source +
                  " has no hosts list; it runs every process on this host");
    }
    share.processes = file.processes;
    share.profiles.assign(share.processes.size(), loopback);
    return share;
  }
  const launch::HostSpec* spec = launch::find_host(*file.deployment, host);
  if (spec == nullptr) {
    return fail("--host '" + host + "' is not a host of " + file.source +
                " (its hosts: " + host_names(*file.deployment) + ")");
  }
  auto base = read_text(loopback);
  if (!base) {
    return std::unexpected(base.error());
  }
  share.host = spec->name;
  share.address = spec->address;
  for (const auto& process : file.processes) {
    if (std::find(spec->processes.begin(), spec->processes.end(), process.name) ==
        spec->processes.end()) {
      continue;
    }
    auto xml = launch::host_profile_xml(*file.deployment, *spec, process.name, *base);
    if (!xml) {
      return std::unexpected(xml.error());
    }
    const std::string path = out_dir + "/dds/" + process.name + ".xml";
    share.processes.push_back(process);
    share.profiles.push_back(path);
    share.files.push_back({path, std::move(*xml)});
  }
  return share;
}

std::string what_to_run_where(const launch::LaunchFile& file,
                              const std::vector<std::string>& argv) {
  std::string command;
  for (const auto& arg : argv) {
    command += (command.empty() ? "" : " ") + arg;
  }
  std::string out = file.source + " is a deployment over " +
                    std::to_string(file.deployment->hosts.size()) +
                    " hosts; run one mrac-launch on each, with --host:\n";
  for (const auto& host : file.deployment->hosts) {
    std::string processes;
    for (const auto& p : host.processes) {
      processes += (processes.empty() ? "" : ", ") + p;
    }
    for (std::size_t i = 0; i < file.deployment->servers.size(); ++i) {
      if (file.deployment->servers[i].host == host.name) {
        processes += std::string(processes.empty() ? "" : ", ") + "discovery server " +
                     (i == 0 ? "(primary)" : "(backup)");
      }
    }
    out += "  on " + host.name + " (" + host.address + "): " + processes + "\n    " + command +
           " --host " + host.name + "\n";
  }
  return out;
}

Result<std::vector<launch::ProcessSpec>> discovery_servers(const launch::LaunchFile& file,
                                                           const std::string& host,
                                                           const std::string& out_dir,
                                                           std::vector<GeneratedFile>& files) {
  std::vector<launch::ProcessSpec> servers;
  if (!file.deployment || file.deployment->discovery != launch::DiscoveryMode::kServer) {
    return servers;
  }
  for (std::size_t i = 0; i < file.deployment->servers.size(); ++i) {
    const auto& server = file.deployment->servers[i];
    if (server.host != host) {
      continue;
    }
    auto xml = launch::server_profile_xml(*file.deployment, i);
    if (!xml) {
      return std::unexpected(xml.error());
    }
    const std::string exec = find_in_path("fast-discovery-server");
    if (exec.empty()) {
      return fail(file.source + ": discovery server " + std::to_string(i) + " runs on host '" +
                  host +
                  "', but fast-discovery-server (Debian package fastdds-tools) is not in "
                  "PATH");
    }
    launch::ProcessSpec spec;
    spec.name = i == 0 ? "discovery_primary" : "discovery_backup";
    // Through sh -c 'cd DIR && exec ...' (same PID): a BACKUP server keeps its state in files
    // in its working directory, which is then <out>/dds, not wherever mrac-launch was started.
    spec.exec = "/bin/sh";
    const std::string path = out_dir + "/dds/" + spec.name + ".xml";
    spec.args = {"-c",
                 "cd \"$0\" && exec \"$@\"",
                 out_dir + "/dds",
                 exec,
                 "-i",
                 std::to_string(i),
                 "-l",
                 launch::host_address(*file.deployment, host),
                 "-p",
                 std::to_string(server.port),
                 "-x",
                 path};
    if (i > 0) {
      spec.args.emplace_back("-b");  // a BACKUP; the XML says so too
    }
    spec.where = file.source + ": discovery.servers[" + std::to_string(i) + "]";
    files.push_back({path, std::move(*xml)});
    servers.push_back(std::move(spec));
  }
  return servers;
}

}  // namespace mrac::launcher
