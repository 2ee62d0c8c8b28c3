#pragma once
/// The lock-step paper run against the in-process experiment (docs/experiment.md): the same
/// per-joint RMS within 1 %, whatever the discovery took (secured, a late process).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "system_run.hpp"

namespace mrac::test {

/// A copy of deploy/launch/sim.yaml at `path` in which `exec` (e.g. "mrac-record") starts
/// `delay_s` seconds late, through /bin/sh. Empty if sim.yaml has no such entry.
inline std::string sim_yaml_with_late(const std::string& exec, int delay_s,
                                      const std::string& path) {
  std::ifstream in(std::string(MRAC_SOURCE_DIR) + "/deploy/launch/sim.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::string entry = "    exec: " + exec + "\n    args: [";
  const auto at = yaml.find(entry);
  if (at == std::string::npos) {
    return {};
  }
  yaml.replace(at, entry.size(),
               "    exec: /bin/sh\n    args: [-c, 'sleep " + std::to_string(delay_s) +
                   "; exec \"$0\" \"$@\"', \"${bin}/" + exec + "\", ");
  std::ofstream(path) << yaml;
  return path;
}

/// The array after `"rms_deg": ` in a JSON text, from `from` on.
inline std::vector<double> rms_after(const std::string& json, std::size_t from) {
  std::vector<double> out;
  const auto pos = json.find("\"rms_deg\": [", from);
  if (pos == std::string::npos) {
    return out;
  }
  const char* p = json.c_str() + pos + std::string("\"rms_deg\": [").size();
  for (int i = 0; i < 4; ++i) {
    char* end = nullptr;
    out.push_back(std::strtod(p, &end));
    p = end + 1;
  }
  return out;
}

/// mrac-experiment's paper scenario, law mrac, slow sine, on the ideal arm: the RMS per joint.
inline std::vector<double> in_process_rms(const std::string& dir) {
  using namespace std::chrono_literals;
  const auto experiment =
      run({std::string(MRAC_BIN_DIR) + "/mrac-experiment", "--scenario", "paper", "--laws", "mrac",
           "--robot", "deploy/robots/arm4_ideal.yaml", "--no-figures", "--out", dir, "--json",
           dir + "/experiment.json", "--root", MRAC_SOURCE_DIR},
          120s, dir + "/experiment.log");
  EXPECT_EQ(experiment.exit_code, 0) << experiment.output;
  const std::string json = read_file(dir + "/experiment.json");
  const auto slow = json.find("\"speed\": \"slow\"");
  EXPECT_NE(slow, std::string::npos) << json;
  return slow == std::string::npos ? std::vector<double>{} : rms_after(json, json.rfind('{', slow));
}

/// Runs `system` (a lock-step paper run of 40 s) to its end, and checks mrac-report's RMS per
/// joint against the in-process experiment's, within 1 %.
inline void expect_lockstep_rms_matches(SystemRun& system, const std::string& experiment_dir) {
  using namespace std::chrono_literals;
  const auto expected = in_process_rms(experiment_dir);
  const auto code = system.launcher().wait_for(240s);
  ASSERT_TRUE(code.has_value()) << system.launch_log();
  ASSERT_EQ(*code, 0) << system.launch_log();
  const auto report = run({std::string(MRAC_BIN_DIR) + "/mrac-report", system.out(), "--law",
                           "mrac", "--duration", "40", "--json", system.out() + "/report.json"},
                          60s, system.out() + "/report.log");
  ASSERT_EQ(report.exit_code, 0) << report.output;
  // The start is unambiguous: the recording shows the drives being enabled (cycle seq0), and
  // the planner's trajectory time runs from seq0 + 1, as in-process (docs/experiment.md).
  double first_state = 1e18, first_enabled = 1e18, first_running = 1e18;
  for (auto& r : read_csv(system.out() + "/recording/JointState.csv")) {
    first_state = std::min(first_state, r["seq"]);
    if ((static_cast<unsigned>(r["flags"]) & 2U) != 0) {
      first_enabled = std::min(first_enabled, r["seq"]);
    }
  }
  for (auto& r : read_csv(system.out() + "/recording/JointSetpoint.csv")) {
    if ((static_cast<unsigned>(r["flags"]) & 1U) != 0) {
      first_running = std::min(first_running, r["seq"]);
    }
  }
  std::printf("recording from cycle %.0f, every drive enabled at %.0f, trajectory from %.0f\n",
              first_state, first_enabled, first_running);
  EXPECT_LT(first_state, first_enabled);
  EXPECT_EQ(first_running, first_enabled + 1);
  const auto measured = rms_after(read_file(system.out() + "/report.json"), 0);
  ASSERT_EQ(expected.size(), 4u);
  ASSERT_EQ(measured.size(), 4u);
  for (std::size_t j = 0; j < 4; ++j) {
    std::printf("joint %zu: distributed %.6f deg, in-process %.6f deg\n", j + 1, measured[j],
                expected[j]);
    EXPECT_NEAR(measured[j], expected[j], 0.01 * expected[j]) << "joint " << j + 1;
  }
}

/// The lock-step arguments of the paper run.
inline std::vector<std::string> lockstep_paper_args() {
  return {"--lockstep", "--law",     "mrac", "--trajectory", "sine:T=20",
          "--duration", "40",        "--timeout", "200"};
}

}  // namespace mrac::test
