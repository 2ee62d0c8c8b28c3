#include "multihost_run.hpp"

#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <stdexcept>
#include <thread>

#include "mrac/launch/launch_file.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;

}  // namespace

MultihostRun::MultihostRun(const NetnsLab& lab, const MultihostOptions& options)
    : lab_(lab), out_(scratch_dir(options.name)), domain_(test_domain_id(options.salt * 17 + 5)) {
  const std::string file = options.launch_file.starts_with("/")
                               ? options.launch_file
                               : std::string(MRAC_SOURCE_DIR) + "/" + options.launch_file;
  auto parsed = launch::load_launch_file(file);
  if (!parsed || !parsed->deployment) {
    throw std::runtime_error(
        file + ": not a deployment file: " + (parsed ? "no hosts" : parsed.error().message));
  }
  const unsigned port =
      20000U + (static_cast<unsigned>(getpid()) * 31U + options.salt * 2U) % 20000U;
  int index = 0;
  for (const auto& host : parsed->deployment->hosts) {
    ++index;
    if (host.address != lab.address(index)) {
      throw std::runtime_error(file + ": host " + host.name + " has address " + host.address +
                               ", the lab's host " + std::to_string(index) + " " +
                               lab.address(index));
    }
    hosts_.push_back(host.name);
    first_process_[host.name] = host.processes.front();
  }
  for (const auto& host : hosts_) {
    std::vector<std::string> extra = options.launch_args;
    extra.insert(extra.end(), {"--host", host});
    const auto argv = launch_argv(file, domain_, out(host), port, options.robot, extra);
    launchers_.emplace(host, ChildProcess::start(lab.in_host(this->index(host), argv),
                                                 out_ + "/" + host + "_stdout.log"));
  }
}

MultihostRun::~MultihostRun() { stop_all(); }

int MultihostRun::index(const std::string& host) const {
  for (std::size_t i = 0; i < hosts_.size(); ++i) {
    if (hosts_[i] == host) {
      return static_cast<int>(i) + 1;
    }
  }
  throw std::runtime_error("no host " + host);
}

RunResult MultihostRun::tool(const std::string& host, const std::string& name,
                             std::vector<std::string> args,
                             std::chrono::milliseconds timeout) const {
  std::vector<std::string> argv = {bin_path(name)};
  argv.insert(argv.end(), args.begin(), args.end());
  argv.insert(argv.end(), {"--domain", std::to_string(domain_), "--dds-profile",
                           out(host) + "/dds/" + first_process_.at(host) + ".xml"});
  return run(lab_.in_host(index(host), argv), timeout, out_ + "/" + host + "_" + name + ".log");
}

bool MultihostRun::wait_for_safety(const std::string& host, const std::string& state,
                                   std::chrono::seconds timeout) const {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    const auto r = tool(host, "mrac-monitor", {"--once"}, 10s);
    if (r.output.find("safety: " + state) != std::string::npos) {
      return true;
    }
    std::this_thread::sleep_for(200ms);
  }
  return false;
}

std::map<std::string, int> MultihostRun::stop_all() {
  std::map<std::string, int> codes;
  for (auto& [host, launcher] : launchers_) {
    if (launcher.running()) {
      launcher.signal(SIGTERM);
    }
  }
  for (auto& [host, launcher] : launchers_) {
    auto code = launcher.wait_for(20s);
    codes[host] = code ? *code : launcher.stop(1000ms);
  }
  return codes;
}

std::string MultihostRun::logs() const {
  std::string text;
  for (const auto& host : hosts_) {
    text += "---- " + host + "\n" + read_file(out_ + "/" + host + "_stdout.log");
  }
  return text;
}

std::optional<double> json_nested_number(const std::string& json, const std::string& object,
                                         const std::string& key) {
  const auto at = json.find("\"" + object + "\":");
  if (at == std::string::npos) {
    return std::nullopt;
  }
  const auto end = json.find('}', at);
  const std::string inner =
      json.substr(at, end == std::string::npos ? std::string::npos : end - at);
  const std::string needle = "\"" + key + "\":";
  const auto pos = inner.find(needle);
  if (pos == std::string::npos) {
    return std::nullopt;
  }
  return std::strtod(inner.c_str() + pos + needle.size(), nullptr);
}

}  // namespace mrac::test
