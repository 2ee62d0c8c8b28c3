#include "mrac/launch/run_summary.hpp"

#include "mrac/common/text.hpp"

namespace mrac::launch {
namespace {

std::string exit_json(const ProcessExit& e) {
  return "{\"pid\": " + std::to_string(e.pid) +
         ", \"exit_code\": " + (e.signal != 0 ? std::string("null") : std::to_string(e.exit_code)) +
         ", \"signal\": " + (e.signal != 0 ? std::to_string(e.signal) : std::string("null")) +
         ", \"during_stop\": " + (e.during_stop ? "true" : "false") + "}";
}

std::string process_json(const ProcessRun& p) {
  const auto quote = [](const std::string& s) { return json_string(s); };
  const auto number = [](int v) { return std::to_string(v); };
  const auto shell = [](const ProcessExit& e) { return std::to_string(e.shell_code()); };
  return "    {\"name\": " + json_string(p.name) + ",\n     \"exec\": " + json_string(p.exec) +
         ",\n     \"args\": " + json_list(p.args, quote) +
         ",\n     \"pids\": " + json_list(p.pids, number) +
         ",\n     \"restarts\": " + std::to_string(p.restarts) +
         ",\n     \"exit_codes\": " + json_list(p.exits, shell) +
         ",\n     \"exits\": " + json_list(p.exits, exit_json) +
         ",\n     \"failed\": " + (p.failure.empty() ? "false" : "true") +
         ",\n     \"failure\": " + (p.failure.empty() ? "null" : json_string(p.failure)) + "}";
}

}  // namespace

std::string to_json(const RunSummary& summary) {
  std::string failed;
  for (const auto& p : summary.processes) {
    if (!p.failure.empty()) {
      failed += (failed.empty() ? "" : ", ") + json_string(p.name);
    }
  }
  std::string processes;
  for (std::size_t i = 0; i < summary.processes.size(); ++i) {
    processes += (i == 0 ? "" : ",\n") + process_json(summary.processes[i]);
  }
  return "{\n  \"launch_file\": " + json_string(summary.launch_file) +
         ",\n  \"out_dir\": " + json_string(summary.out_dir) +
         ",\n  \"end_reason\": " + json_string(summary.end_reason) +
         ",\n  \"exit_code\": " + std::to_string(summary.exit_code) +
         ",\n  \"wall_time_s\": " + fixed_text(summary.wall_time_s, 3) + ",\n  \"failed\": [" +
         failed + "],\n  \"processes\": [\n" + processes + "\n  ]\n}\n";
}

}  // namespace mrac::launch
