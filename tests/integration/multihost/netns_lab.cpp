#include "netns_lab.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <sstream>

#include "process.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;

const std::string kScript = std::string(MRAC_SOURCE_DIR) + "/tests/integration/multihost/netns.sh";

RunResult netns(const std::vector<std::string>& args, const std::string& log_name) {
  std::vector<std::string> argv = {"/bin/bash", kScript};
  argv.insert(argv.end(), args.begin(), args.end());
  return run(argv, 30s,
             scratch_dir("netns_" + log_name + "_" + std::to_string(getpid())) + "/netns.log");
}

}  // namespace

std::optional<NetnsLab> NetnsLab::create(int hosts, std::string& why) {
  netns({"stale"}, "stale");
  const std::string prefix = "mh" + std::to_string(getpid());
  const auto up = netns({"up", prefix, kLabSubnet, std::to_string(hosts)}, "up");
  if (up.exit_code != 0) {
    why = up.exit_code == 77
              ? "network namespaces cannot be made here (needs CAP_NET_ADMIN; run as root)"
              : "netns.sh up failed: " + up.output;
    netns({"down", prefix}, "down");
    return std::nullopt;
  }
  return NetnsLab(prefix);
}

NetnsLab::~NetnsLab() {
  if (!prefix_.empty()) {
    netns({"down", prefix_}, "down");
  }
}

NetnsLab::NetnsLab(NetnsLab&& other) noexcept : prefix_(std::move(other.prefix_)) {
  other.prefix_.clear();
}

std::string NetnsLab::ns(int index) const { return prefix_ + "-h" + std::to_string(index); }

std::string NetnsLab::address(int index) const {
  return std::string(kLabSubnet) + "." + std::to_string(index);
}

std::vector<std::string> NetnsLab::in_host(int index, const std::vector<std::string>& argv) const {
  std::vector<std::string> out = {"/usr/sbin/ip", "netns", "exec", ns(index)};
  out.insert(out.end(), argv.begin(), argv.end());
  return out;
}

bool NetnsLab::set_link(int index, bool up) const {
  return netns({"link", prefix_, std::to_string(index), up ? "up" : "down"}, "link").exit_code == 0;
}

std::vector<std::string> NetnsLab::namespaces() const { return lab_namespaces(prefix_); }

std::vector<std::string> lab_namespaces(const std::string& prefix) {
  const auto list = run({"/usr/sbin/ip", "netns", "list"}, 10s,
                        scratch_dir("netns_list_" + std::to_string(getpid())) + "/list.log");
  std::vector<std::string> out;
  std::istringstream lines(list.output);
  for (std::string line; std::getline(lines, line);) {
    const std::string name = line.substr(0, line.find(' '));
    if (name.rfind(prefix + "-", 0) == 0) {
      out.push_back(name);
    }
  }
  return out;
}

}  // namespace mrac::test

namespace mrac::test {

std::string leftover_processes() {
  const std::string bin = MRAC_BIN_DIR;
  const std::string out = std::filesystem::path(MRAC_BIN_DIR).parent_path().string() + "/test-out";
  std::string found;
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || name.find_first_not_of("0123456789") != std::string::npos) {
      continue;
    }
    const int pid = std::stoi(name);
    if (pid == getpid() || pid == getppid()) {
      continue;
    }
    std::string cmdline = read_file(entry.path().string() + "/cmdline");
    std::replace(cmdline.begin(), cmdline.end(), '\0', ' ');
    if (cmdline.find(bin) != std::string::npos || cmdline.find(out) != std::string::npos) {
      found += name + " " + cmdline.substr(0, 200) + "\n";
    }
  }
  return found;
}

}  // namespace mrac::test
