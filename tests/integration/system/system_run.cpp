#include "system_run.hpp"

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>
#include <utility>

namespace mrac::test {

SystemRun::SystemRun(const SystemOptions& options)
    : out_(scratch_dir(options.name)),
      domain_(test_domain_id(options.salt * 17 + 3)),
      launcher_([&] {
        const unsigned port =
            20000U + (static_cast<unsigned>(getpid()) * 31U + options.salt * 2U) % 20000U;
        const std::string launch_file =
            options.launch_file.empty()
                ? std::string(MRAC_SOURCE_DIR) + "/deploy/launch/sim.yaml"
                : options.launch_file;
        const auto argv =
            launch_argv(launch_file, domain_, out_, port, options.robot, options.launch_args);
        return ChildProcess::start(argv, out_ + "/launch_stdout.log");
      }()) {}

RunResult SystemRun::tool(const std::string& name, std::vector<std::string> args,
                          std::chrono::milliseconds timeout) const {
  return run_tool(name, std::move(args), domain_, out_, timeout);
}

bool SystemRun::wait_for_safety(const std::string& state, std::chrono::seconds timeout) const {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    const auto r = tool("mrac-monitor", {"--once"}, std::chrono::seconds(10));
    if (r.output.find("safety: " + state) != std::string::npos) {
      return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  return false;
}

std::string SystemRun::launch_log() const {
  return read_file(out_ + "/launch_stdout.log") + read_file(out_ + "/logs/launch.log");
}

std::optional<double> json_number(const std::string& json, const std::string& key) {
  const std::string needle = "\"" + key + "\":";
  const auto pos = json.find(needle);
  if (pos == std::string::npos) {
    return std::nullopt;
  }
  return std::strtod(json.c_str() + pos + needle.size(), nullptr);
}

std::vector<std::map<std::string, double>> read_csv(const std::string& path) {
  std::vector<std::map<std::string, double>> rows;
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line)) {
    return rows;
  }
  std::vector<std::string> names;
  std::stringstream header(line);
  for (std::string cell; std::getline(header, cell, ',');) {
    names.push_back(cell);
  }
  while (std::getline(in, line)) {
    std::map<std::string, double> row;
    std::stringstream cells(line);
    std::size_t i = 0;
    for (std::string cell; std::getline(cells, cell, ',') && i < names.size(); ++i) {
      row[names[i]] = std::strtod(cell.c_str(), nullptr);
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace mrac::test
