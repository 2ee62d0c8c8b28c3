#include "fault_run.hpp"

#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>
#include <utility>

#include "mrac/dds/shm_segments.hpp"
#include "system_run.hpp"

namespace mrac::test {
namespace {

// deploy/launch/sim.yaml, or a copy of it without the planner's `ends_run` (so that a test can
// kill the planner and watch the others react) and with extra arm simulator options.
std::string launch_file(const FaultRunOptions& options, const std::string& out) {
  const std::string original = std::string(MRAC_SOURCE_DIR) + "/deploy/launch/sim.yaml";
  if (options.planner_ends_run && options.arm_sim_args.empty() && options.restart.empty() &&
      options.standby.empty() && options.process_lines.empty()) {
    return original;
  }
  std::string extra;
  for (const auto& a : options.arm_sim_args) {
    extra += ", \"" + a + "\"";
  }
  const std::string arm_sim_bus = "--bus, \"caneth:${can_port_sim}@127.0.0.1:${can_port_gw}\"";
  std::ifstream in(original);
  const std::string path = out + "/sim_fault.yaml";
  std::ofstream copy(path);
  bool in_standby = false;
  for (std::string line; std::getline(in, line);) {
    if (line.starts_with("  - name: ")) {
      in_standby = std::find(options.standby.begin(), options.standby.end(), line.substr(10)) !=
                   options.standby.end();
    }
    // The failover cases keep the killed primary down; the rejoin case restarts it (warm, then
    // synchronised, through restart_args below).
    if (in_standby && !options.rejoin &&
        (line.starts_with("    restart:") || line.starts_with("    max_restarts:") ||
         line.starts_with("    backoff_s:"))) {
      continue;
    }
    if (!options.planner_ends_run && line.find("ends_run: true") != std::string::npos) {
      continue;
    }
    const auto bus = line.find(arm_sim_bus + "]");
    if (bus != std::string::npos) {
      line = line.substr(0, bus) + arm_sim_bus + extra + "]";
    }
    copy << line << "\n";
    for (const auto& name : options.restart) {
      if (line == "  - name: " + name) {
        copy << "    restart: on-failure\n    backoff_s: 0.5\n";
      }
    }
    for (const auto& name : options.standby) {
      if (line == "  - name: " + name) {
        copy << "    standby: true\n";
        if (options.rejoin) {
          // The joint controller's participant is mrac-joint-N for the process jointN.
          copy << "    restart_args: [--warm-start, \"${out}/state/mrac-joint-" << name.substr(5)
               << "-backup.yaml\", --sync-s, \"" << options.rejoin_sync_s << "\"]\n";
        }
      }
    }
    for (const auto& [name, text] : options.process_lines) {
      if (line == "  - name: " + name) {
        copy << text << "\n";
      }
    }
  }
  return path;
}

}  // namespace

FaultRun::ShmCleanupOnExit::~ShmCleanupOnExit() {
  (void)dds::remove_dead_shm_segments(dds::kShmDir, std::chrono::seconds(1));
}

FaultRun::FaultRun(const FaultRunOptions& options)
    : out_(scratch_dir(options.name)),
      domain_(test_domain_id(options.salt * 13 + 101)),
      launcher_([&] {
        const unsigned port =
            21000U + (static_cast<unsigned>(getpid()) * 37U + options.salt * 2U) % 20000U;
        const auto argv = launch_argv(launch_file(options, out_), domain_, out_, port,
                                      options.robot, options.launch_args);
        return ChildProcess::start(argv, out_ + "/launch_stdout.log");
      }()) {}

std::string FaultRun::log(const std::string& process) const {
  return read_file(out_ + "/logs/" + process + ".log");
}

pid_t FaultRun::pid(const std::string& process) const {
  const std::regex start("--- mrac-launch: " + process + " start [0-9]+, pid ([0-9]+)");
  pid_t found = -1;
  std::istringstream in(log(process));
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (std::regex_search(line, m, start)) {
      found = static_cast<pid_t>(std::stol(m[1]));
    }
  }
  return found;
}

int FaultRun::starts(const std::string& process) const {
  int n = 0;
  std::istringstream in(log(process));
  for (std::string line; std::getline(in, line);) {
    n += line.rfind("--- mrac-launch: " + process + " start ", 0) == 0 ? 1 : 0;
  }
  return n;
}

bool FaultRun::wait_for_state(int state, std::chrono::seconds timeout,
                              std::int64_t after_ns) const {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    for (const auto& r : rows("SafetyState")) {
      if (static_cast<int>(r.at("state")) == state &&
          r.at("stamp_ns") >= static_cast<double>(after_ns)) {
        return true;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return false;
}

std::optional<int> FaultRun::finish() {
  launcher_.signal(SIGTERM);
  return launcher_.wait_for(std::chrono::seconds(40));
}

RunResult FaultRun::tool(const std::string& name, std::vector<std::string> args,
                         std::chrono::milliseconds timeout) const {
  return run_tool(name, std::move(args), domain_, out_, timeout);
}

std::vector<Row> FaultRun::rows(const std::string& topic) const {
  return read_csv(out_ + "/recording/" + topic + ".csv");
}

void report_ms(const std::string& fault_case, const std::string& what, double value_ms) {
  report(fault_case, what, value_ms, "ms");
}

void report(const std::string& fault_case, const std::string& what, double value,
            const std::string& unit) {
  std::printf("FAULT_MEASURE %s %s %.3f %s\n", fault_case.c_str(), what.c_str(), value,
              unit.c_str());
  std::fflush(stdout);
}

std::vector<Row> of_joint(const std::vector<Row>& rows, int joint_id) {
  std::vector<Row> out;
  for (const auto& r : rows) {
    const auto it = r.find("joint_id");
    if (it != r.end() && static_cast<int>(it->second) == joint_id) {
      out.push_back(r);
    }
  }
  return out;
}

namespace {
// Appends to `out` every jump of more than one in `key` per (joint, writer) up to `until_ns`.
void seq_gaps(const std::vector<Row>& rows, const std::string& topic, const std::string& key,
              double since_ns, double until_ns, std::string& out) {
  std::map<std::pair<double, double>, double> last;  // (joint_id, writer_id) -> last value
  for (const auto& r : rows) {
    if (r.at("receive_ns") < since_ns || r.at("receive_ns") > until_ns) {
      continue;
    }
    const auto joint = r.find("joint_id");
    const std::pair<double, double> id{joint == r.end() ? 0.0 : joint->second, r.at("writer_id")};
    const double value = r.at(key);
    const auto it = last.find(id);
    if (it != last.end() && value > it->second + 1.0) {
      out += topic + " joint " + std::to_string(static_cast<int>(id.first)) + ": " + key + " " +
             std::to_string(static_cast<long long>(it->second)) + " -> " +
             std::to_string(static_cast<long long>(value)) + "; ";
    }
    if (it == last.end() || value > it->second) {
      last[id] = value;
    }
  }
  if (last.empty()) {
    out += topic + ": no samples; ";
  }
}
}  // namespace

std::string recording_gaps(const FaultRun& run, double from_ns, double until_ns,
                           bool expect_fault) {
  // From the first RUNNING on: before it, processes are still matching (a late-joining
  // reader of the TRANSIENT_LOCAL SafetyState gets only the latest sample, by design).
  std::string out;
  const auto safety = run.rows("SafetyState");
  double since_ns = until_ns;
  for (const auto& r : safety) {
    if (static_cast<int>(r.at("state")) == 2) {
      since_ns = r.at("receive_ns");
      break;
    }
  }
  seq_gaps(run.rows("JointState"), "JointState", "seq", since_ns, until_ns, out);
  seq_gaps(safety, "SafetyState", "counter", since_ns, until_ns, out);
  bool fault = false;
  for (const auto& r : safety) {
    fault = fault || (r.at("stamp_ns") >= from_ns && static_cast<int>(r.at("state")) == 5 &&
                      r.at("reason_code") != 0.0);
  }
  const std::string csv = read_file(run.out() + "/recording/SafetyState.csv");
  if (expect_fault && (!fault || csv.find(",\"\"\n") != std::string::npos)) {
    out += "no FAULT SafetyState with a reason after the fault, or an empty reason text; ";
  }
  return out;
}

std::optional<std::int64_t> log_line_time_ns(const std::string& line) {
  std::tm tm{};
  int ms = 0;
  if (std::sscanf(line.c_str(), "%4d-%2d-%2dT%2d:%2d:%2d.%3d", &tm.tm_year, &tm.tm_mon, &tm.tm_mday,
                  &tm.tm_hour, &tm.tm_min, &tm.tm_sec, &ms) != 7) {
    return std::nullopt;
  }
  tm.tm_year -= 1900;
  tm.tm_mon -= 1;
  return static_cast<std::int64_t>(timegm(&tm)) * 1'000'000'000 +
         static_cast<std::int64_t>(ms) * 1'000'000;
}

}  // namespace mrac::test
