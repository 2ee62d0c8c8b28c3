// Discovery over namespace hosts, both ways the deployment file offers (docs/deployment.md): static
// unicast peers and a primary + backup Fast DDS discovery server (fast-discovery-server from
// Debian's fastdds-tools). Times from start to all matched, and losing the primary mid-run.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <fstream>
#include <thread>

#include "lab_test.hpp"
#include "mrac/common/clock.hpp"
#include "mrac/launch/host_profile.hpp"
#include "mrac/launch/launch_file.hpp"
#include "multihost_run.hpp"
#include "system_run.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;
using MultihostDiscovery = LabTest;

constexpr int kHosts = 3;
constexpr int kProbesPerHost = 4;  // 12 participants in all

std::string deployment_text(bool server) {
  std::string text =
      "hosts:\n"
      "  - {name: h1, address: 10.77.14.1, processes: [p1_1, p1_2, p1_3, p1_4]}\n"
      "  - {name: h2, address: 10.77.14.2, processes: [p2_1, p2_2, p2_3, p2_4]}\n"
      "  - {name: h3, address: 10.77.14.3, processes: [p3_1, p3_2, p3_3, p3_4]}\n";
  if (server) {
    text +=
        "discovery:\n  mode: server\n  servers:\n    - {host: h1, port: 11811}\n"
        "    - {host: h3, port: 11812}\n";
  }
  text += "processes:\n";
  for (int h = 1; h <= kHosts; ++h) {
    for (int p = 1; p <= kProbesPerHost; ++p) {
      text += "  - {name: p" + std::to_string(h) + "_" + std::to_string(p) +
              ", exec: discovery_probe}\n";
    }
  }
  return text;
}

bool fast_discovery_server_installed() {
  return access("/usr/bin/fast-discovery-server", X_OK) == 0;
}

// Starts 12 probes (4 per host) at one instant; the slowest one's start-to-all-matched time in
// ms, or a negative value when one did not match everything within 20 s.
double all_matched_ms(const NetnsLab& lab, bool server, const std::string& name) {
  const std::string dir = scratch_dir(name);
  auto file = launch::parse_launch_file(deployment_text(server), name + ".yaml");
  EXPECT_TRUE(file.has_value()) << (file ? "" : file.error().message);
  if (!file) {
    return -1;
  }
  const auto& d = *file->deployment;
  const std::string loopback = read_file(std::string(MRAC_SOURCE_DIR) + "/deploy/dds/loopback.xml");
  const unsigned domain = test_domain_id(server ? 11 : 10);
  std::vector<ChildProcess> servers;
  for (std::size_t i = 0; server && i < d.servers.size(); ++i) {
    const std::string xml_path = dir + "/server" + std::to_string(i) + ".xml";
    std::ofstream(xml_path) << launch::server_profile_xml(d, i).value_or("");
    const int host = d.servers[i].host == "h1" ? 1 : 3;
    // In `dir`: a BACKUP server writes its state files to its working directory.
    std::vector<std::string> argv = {"/bin/sh",
                                     "-c",
                                     "cd \"$0\" && exec \"$@\"",
                                     dir,
                                     "/usr/bin/fast-discovery-server",
                                     "-i",
                                     std::to_string(i),
                                     "-l",
                                     lab.address(host),
                                     "-p",
                                     std::to_string(d.servers[i].port),
                                     "-x",
                                     xml_path};
    servers.push_back(
        ChildProcess::start(lab.in_host(host, argv), dir + "/server" + std::to_string(i) + ".log"));
  }
  if (server) {
    std::this_thread::sleep_for(1s);  // the servers up before the clients, as in a deployment
  }
  const std::int64_t start_ns = realtime_ns();
  std::vector<ChildProcess> probes;
  std::vector<std::string> logs;
  for (int h = 1; h <= kHosts; ++h) {
    for (const auto& process : d.hosts[static_cast<std::size_t>(h - 1)].processes) {
      const std::string xml_path = dir + "/" + process + ".xml";
      std::ofstream(xml_path) << launch::host_profile_xml(
                                     d, d.hosts[static_cast<std::size_t>(h - 1)], process, loopback)
                                     .value_or("");
      logs.push_back(dir + "/" + process + ".log");
      probes.push_back(ChildProcess::start(
          lab.in_host(
              h, {bin_path("discovery_probe"), "--peers", std::to_string(kHosts * kProbesPerHost),
                  "--start-ns", std::to_string(start_ns), "--timeout-s", "20", "--name", process,
                  "--domain", std::to_string(domain), "--dds-profile", xml_path}),
          logs.back()));
    }
  }
  double slowest_ms = 0;
  for (std::size_t i = 0; i < probes.size(); ++i) {
    const auto until = std::chrono::steady_clock::now() + 25s;
    std::string log;
    while (std::chrono::steady_clock::now() < until &&
           (log = read_file(logs[i])).find("matched_ms") == std::string::npos &&
           log.find("timeout") == std::string::npos && probes[i].running()) {
      std::this_thread::sleep_for(20ms);
    }
    const auto at = log.find("matched_ms ");
    if (at == std::string::npos) {
      ADD_FAILURE() << logs[i] << ": " << log;
      slowest_ms = -1;
      continue;
    }
    if (slowest_ms >= 0) {
      slowest_ms = std::max(slowest_ms, std::strtod(log.c_str() + at + 11, nullptr));
    }
  }
  for (auto& p : probes) {
    p.stop(1000ms);
  }
  for (auto& s : servers) {
    s.stop(1000ms);
  }
  return slowest_ms;
}

TEST_F(MultihostDiscovery, TwelveParticipantsOnThreeHostsAllMatchWithStaticPeersAndWithServers) {
  if (!fast_discovery_server_installed()) {
    GTEST_SKIP() << "fast-discovery-server is missing (Debian package fastdds-tools; "
                    "deploy/lib/setup.sh installs it)";
  }
  std::string why;
  auto lab = NetnsLab::create(kHosts, why);
  if (!lab) {
    GTEST_SKIP() << why;
  }
  const double static_ms = all_matched_ms(*lab, false, "multihost_discovery_static");
  const double server_ms = all_matched_ms(*lab, true, "multihost_discovery_server");
  std::printf(
      "MULTIHOST discovery, 12 participants on 3 hosts, start to all matched: static "
      "peers %.0f ms, discovery server (primary + backup) %.0f ms\n",
      static_ms, server_ms);
  EXPECT_GE(static_ms, 0.0);
  EXPECT_GE(server_ms, 0.0);
}

// The process's PID from its host's launch.log ("started NAME (pid N").
int started_pid(const std::string& launch_log, const std::string& process, int nth = 1) {
  const std::string needle = "started " + process + " (pid ";
  std::size_t at = 0;
  for (int i = 0; i < nth; ++i) {
    at = launch_log.find(needle, i == 0 ? 0 : at + 1);
    if (at == std::string::npos) {
      return -1;
    }
  }
  return std::atoi(launch_log.c_str() + at + needle.size());
}

double late_commands(const std::string& recording, double at_ns) {
  double late = NAN;
  for (const auto& r : read_csv(recording + "/GatewayStatus.csv")) {
    if (r.at("receive_ns") <= at_ns) {
      late = r.at("drives_0_late_commands") + r.at("drives_1_late_commands") +
             r.at("drives_2_late_commands") + r.at("drives_3_late_commands");
    }
  }
  return late;
}

TEST_F(MultihostDiscovery,
       KillingThePrimaryServerKeepsTheLoopAndARestartedControllerUsesTheBackup) {
  if (!fast_discovery_server_installed()) {
    GTEST_SKIP() << "fast-discovery-server is missing (Debian package fastdds-tools)";
  }
  std::string why;
  auto lab = NetnsLab::create(3, why);
  if (!lab) {
    GTEST_SKIP() << why;
  }
  // multihost.yaml with discovery servers: the primary on io, the backup on joints34.
  std::string text = read_file(std::string(MRAC_SOURCE_DIR) + "/deploy/launch/multihost.yaml");
  const std::string from = "discovery:\n  mode: static\n";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(),
               "discovery:\n  mode: server\n  servers:\n    - {host: io, port: 11811}\n"
               "    - {host: joints34, port: 11812}\n");
  const std::string file = scratch_dir("multihost_ds_file") + "/multihost_ds.yaml";
  std::ofstream(file) << text;
  MultihostRun multi(
      *lab, {"multihost_ds", file, {"--law", "mrac", "--duration", "90", "--rate", "100"}, 47});
  ASSERT_TRUE(multi.wait_for_safety("joints34", "RUNNING", 60s)) << multi.logs();
  std::this_thread::sleep_for(10s);  // a baseline window of late commands before the kill
  const std::string io_log = read_file(multi.out("io") + "/logs/launch.log");
  const int primary = started_pid(io_log, "discovery_primary");
  ASSERT_GT(primary, 0) << io_log;
  const double kill_ns = static_cast<double>(realtime_ns());
  ASSERT_EQ(::kill(primary, SIGKILL), 0);
  std::this_thread::sleep_for(10s);
  const double after_ns = static_cast<double>(realtime_ns());
  const std::string recording = multi.out("joints34") + "/recording";
  std::this_thread::sleep_for(1s);  // the recorder flushed past after_ns
  // The case needs a running loop at the kill: a fault before it (seen once: planner silent
  // 4 s before, at load 5) would make "no late commands" vacuous, drives being disabled.
  double state_at_kill = NAN;
  double reason_at_kill = NAN;
  for (const auto& r : read_csv(recording + "/SafetyState.csv")) {
    if (r.at("stamp_ns") <= kill_ns) {
      state_at_kill = r.at("state");
      reason_at_kill = r.at("reason_code");
    }
  }
  ASSERT_EQ(state_at_kill, 2.0) << "not RUNNING when the primary was killed (reason "
                                << reason_at_kill << "): the case did not happen";
  const double late_start = late_commands(recording, kill_ns - 10e9);
  const double late_kill = late_commands(recording, kill_ns);
  const double late_after = late_commands(recording, after_ns);
  std::printf(
      "MULTIHOST discovery server: late commands in the 10 s before the primary's kill: "
      "%.0f, in the 10 s after: %.0f (of 4000 each)\n",
      late_kill - late_start, late_after - late_kill);
  // "Without late commands": the real-time criterion, at most 0.1 % of the 4000 commands of
  // the 10 s (single cycles with all four late are this loaded machine's stalls, seen on one
  // host too: docs/performance.md).
  EXPECT_LE(late_after - late_kill, 4.0) << "the loop kept running without late commands";
  // Read from the recording: a monitor started now would itself need the backup to discover.
  double state_after = NAN;
  for (const auto& r : read_csv(recording + "/SafetyState.csv")) {
    if (r.at("stamp_ns") <= after_ns) {
      state_after = r.at("state");
    }
  }
  EXPECT_EQ(state_after, 2.0) << "still RUNNING 10 s after the kill";

  // A controller restarted now can only discover through the backup.
  const std::string joints_log = read_file(multi.out("joints12") + "/logs/launch.log");
  const int joint1 = started_pid(joints_log, "joint1");
  ASSERT_GT(joint1, 0);
  ASSERT_EQ(::kill(joint1, SIGKILL), 0);
  bool restarted = false;
  for (int i = 0; i < 100 && !restarted; ++i) {
    std::this_thread::sleep_for(100ms);
    restarted = started_pid(read_file(multi.out("joints12") + "/logs/launch.log"), "joint1", 2) > 0;
  }
  ASSERT_TRUE(restarted) << "the launcher did not restart joint1";
  ASSERT_TRUE(multi.wait_for_safety("joints34", "FAULT", 20s)) << "the lost controller faults";
  std::this_thread::sleep_for(3s);  // the new participant discovers through the backup
  const double reset_ns = static_cast<double>(realtime_ns());
  const auto reset = multi.tool("io", "mrac-move", {"--reset"}, 15s);
  ASSERT_EQ(reset.exit_code, 0) << reset.output;
  bool running = false;
  for (int i = 0; i < 100 && !running; ++i) {
    for (const auto& r : read_csv(recording + "/SafetyState.csv")) {
      running = running || (r.at("stamp_ns") >= reset_ns && r.at("state") == 2.0);
    }
    std::this_thread::sleep_for(200ms);
  }
  EXPECT_TRUE(running) << "RUNNING after the reset needs the restarted joint 1's commands at the "
                          "gateway: it found its peers through the backup\n"
                       << multi.logs();
}

}  // namespace
}  // namespace mrac::test
