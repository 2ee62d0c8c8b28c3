// The gateway's wait for its DDS peers before cycle 1 (seconds under DDS Security) with the
// drives brought up: its master heartbeat goes on (BusMaster::keep_alive()), so the drives'
// heartbeat consumers (0x1016, 150 ms) keep seeing it and never time out. Before, the wait
// sent no heartbeat: a drive whose consumer a bring-up heartbeat had armed sent EMCY 0x8130
// 150 ms into the wait, which the supervisor takes for a drive fault (docs/can-protocol.md).
// The simulator's bus log shows every master heartbeat (COB-ID 0x77F) the drives received.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "mrac/common/clock.hpp"
#include "process.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;

// The times (realtime ns) of the master heartbeats in a candump -L log.
std::vector<std::int64_t> master_heartbeats_ns(const std::string& log) {
  std::vector<std::int64_t> out;
  std::istringstream lines(log);
  for (std::string line; std::getline(lines, line);) {
    long long s = 0;
    long long us = 0;
    if (line.find(" 77F#") != std::string::npos &&
        std::sscanf(line.c_str(), "(%lld.%lld)", &s, &us) == 2) {
      out.push_back(static_cast<std::int64_t>(s) * 1'000'000'000 +
                    static_cast<std::int64_t>(us) * 1'000);
    }
  }
  return out;
}

TEST(GatewayWait, TheDrivesKeepSeeingTheMasterHeartbeatWhileTheGatewayWaitsForItsPeers) {
  const std::string dir = scratch_dir("gateway_wait");
  const unsigned domain = test_domain_id(7);
  const unsigned port = 35000 + (static_cast<unsigned>(getpid()) % 5000) * 2;
  const std::string sim_port = std::to_string(port);
  const std::string gw_port = std::to_string(port + 1);
  const std::string robot = "deploy/robots/arm4_ideal.yaml";
  auto sim =
      ChildProcess::start({bin_path("mrac-arm-sim"), "--root", MRAC_SOURCE_DIR, "--robot", robot,
                           "--rate", "100", "--bus", "caneth:" + sim_port + "@127.0.0.1:" + gw_port,
                           "--bus-log", dir + "/bus.log", "--log-level", "info"},
                          dir + "/arm_sim.log");
  // No controller on this domain: the gateway stays in its wait before cycle 1.
  auto gateway = ChildProcess::start(
      {bin_path("mrac-gateway"), "--root", MRAC_SOURCE_DIR, "--domain", std::to_string(domain),
       "--robot", robot, "--rate", "100", "--lockstep", "--bus",
       "caneth:" + gw_port + "@127.0.0.1:" + sim_port, "--log-level", "info"},
      dir + "/gateway.log");
  const auto end = std::chrono::steady_clock::now() + 30s;
  while (read_file(dir + "/gateway.log").find("cycling at") == std::string::npos &&
         gateway.running() && std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(20ms);
  }
  ASSERT_NE(read_file(dir + "/gateway.log").find("cycling at"), std::string::npos)
      << "the drives were not brought up: " << read_file(dir + "/gateway.log");
  const std::int64_t wait_from_ns = realtime_ns();
  std::this_thread::sleep_for(1500ms);  // ten times the drives' consumer time
  const std::int64_t wait_to_ns = realtime_ns();
  const std::string gateway_log = read_file(dir + "/gateway.log");
  EXPECT_TRUE(gateway.running()) << gateway_log;
  EXPECT_EQ(gateway_log.find("starting the cycle"), std::string::npos)
      << "the gateway did not wait: " << gateway_log;
  sim.stop();  // first: 150 ms after the gateway stops, the drives do time out
  gateway.stop();

  std::vector<std::int64_t> beats;
  for (const std::int64_t t : master_heartbeats_ns(read_file(dir + "/bus.log"))) {
    if (t >= wait_from_ns && t <= wait_to_ns) {
      beats.push_back(t);
    }
  }
  // 50 ms producer time: about 30 in 1.5 s.
  EXPECT_GE(beats.size(), 20U) << "master heartbeats during the wait";
  std::int64_t longest_gap_ns = 0;
  std::int64_t previous = wait_from_ns;
  for (const std::int64_t t : beats) {
    longest_gap_ns = std::max(longest_gap_ns, t - previous);
    previous = t;
  }
  longest_gap_ns = std::max(longest_gap_ns, wait_to_ns - previous);
  std::printf("GATEWAY_WAIT master heartbeats in 1.5 s of waiting: %zu, longest gap %.1f ms\n",
              beats.size(), static_cast<double>(longest_gap_ns) / 1e6);
  EXPECT_LT(longest_gap_ns, 150'000'000) << "the drives' consumer time";
  const std::string sim_log = read_file(dir + "/arm_sim.log");
  EXPECT_EQ(sim_log.find("last EMCY 0x8130"), std::string::npos)
      << "a drive's heartbeat consumer timed out while the gateway waited: " << sim_log;
}

}  // namespace
}  // namespace mrac::test
