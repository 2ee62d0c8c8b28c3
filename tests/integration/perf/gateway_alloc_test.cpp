// Zero allocations in whole gateway cycles after warm-up (docs/performance.md): SYNC, the TPDOs
// from the real mrac-arm-sim over CAN-ETH, four JointState writes, the wait for the four
// JointCommands, the CiA 402 decisions and the RPDO batch, with the drives in Operation
// enabled. Lock-step, so that the result does not depend on the load of the machine. The
// controllers and the supervisor are stood in for by a forked DDS process. DDS runs on UDP
// loopback (udp_profile.hpp).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <csignal>
#include <memory>
#include <thread>

#include "alloc_counter.hpp"
#include "gateway_node.hpp"
#include "mrac/common/clock.hpp"
#include "mrac/config/config_node.hpp"
#include "mrac/config/drive_config.hpp"
#include "mrac/msg/wire.hpp"
#include "process.hpp"
#include "udp_profile.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;

constexpr double kRateHz = 500.0;
constexpr int kWarmUp = 1000;
constexpr int kCounted = 300;
const std::string kRobot = std::string(MRAC_SOURCE_DIR) + "/deploy/robots/arm4.yaml";

std::atomic<bool> g_stop{false};

dds::ParticipantConfig participant_config(const char* name, unsigned domain,
                                          const std::string& profile) {
  dds::ParticipantConfig pc;
  pc.profile_file = profile;
  pc.domain_id = domain;
  pc.name = name;
  return pc;
}

// Four controllers answering every JointState with 0 V, and a supervisor saying RUNNING.
// Exits 0 on SIGTERM when every joint was seen in Operation enabled.
[[noreturn]] void stand_in(unsigned domain, const std::string& profile) {
  std::signal(SIGTERM, [](int) { g_stop.store(true); });
  auto participant =
      dds::Participant::create(participant_config("perf-gateway-peers", domain, profile));
  if (!participant) {
    _exit(2);
  }
  const auto loop =
      dds::loop_qos(std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / kRateHz)));
  // One command writer per joint, in the joint's partition, where the gateway reads joint N.
  std::array<std::unique_ptr<dds::Publisher<msg::JointCommand>>, 4> commands;
  for (int j = 1; j <= 4; ++j) {
    auto in_partition = loop;
    in_partition.partition = dds::joint_partition(j);
    auto made = dds::Publisher<msg::JointCommand>::create(**participant, in_partition);
    if (!made) {
      _exit(3);
    }
    commands[static_cast<std::size_t>(j - 1)] = std::move(*made);
  }
  auto safety =
      dds::Publisher<msg::SafetyState>::create(**participant, {dds::QosPreset::kState, {}, {}, {}});
  if (!safety) {
    _exit(3);
  }
  std::atomic<unsigned> enabled_mask{0};
  dds::SubscriberCallbacks<msg::JointState> on_state;
  on_state.on_sample = [&](const msg::JointState& s, const dds::SampleMeta&) {
    if (s.joint_id() < 1 || s.joint_id() > static_cast<std::uint32_t>(wire::kJointCount)) {
      return;
    }
    dds::Publisher<msg::JointCommand>* writer = commands[s.joint_id() - 1].get();
    if (s.drive_state() == static_cast<std::uint8_t>(wire::DriveStateId::kOperationEnabled)) {
      enabled_mask.fetch_or(1U << s.joint_id());
    }
    msg::JointCommand c;
    c.joint_id(s.joint_id());
    c.seq(s.seq());
    c.state_received_ns(realtime_ns());
    c.voltage_v(0.0);
    c.stamp_ns(realtime_ns());
    writer->write(c);
  };
  auto states = dds::Subscriber<msg::JointState>::create(**participant, loop, on_state);
  if (!states) {
    _exit(4);
  }
  msg::SafetyState running;
  running.state(2);
  running.stop_category(255);
  for (std::uint64_t counter = 1; !g_stop.load(); ++counter) {
    running.counter(counter);
    running.stamp_ns(realtime_ns());
    (*safety)->write(running);
    std::this_thread::sleep_for(50ms);
  }
  _exit(enabled_mask.load() == 0b11110 ? 0 : 1);
}

TEST(GatewayAlloc, CycleAllocatesNothingAfterWarmUp) {
  // Arrange: the stand-in peers, the arm simulator, then the gateway in this process.
  const unsigned domain = test_domain_id(13);
  const int port = 14000 + 2 * static_cast<int>(domain);
  const std::string dir = scratch_dir("perf_gateway_alloc");
  const std::string profile = udp_loopback_profile(dir);
  const pid_t peers = fork();  // before this process uses DDS
  ASSERT_GE(peers, 0);
  if (peers == 0) {
    stand_in(domain, profile);
  }
  auto sim = ChildProcess::start(
      {std::string(MRAC_BIN_DIR) + "/mrac-arm-sim", "--root", MRAC_SOURCE_DIR, "--robot", kRobot,
       "--rate", "500", "--bus",
       "caneth:" + std::to_string(port) + "@127.0.0.1:" + std::to_string(port + 1), "--timeout",
       "120", "--log-level", "warn"},
      dir + "/arm_sim.log");
  auto yaml = config::ConfigNode::load_file(kRobot);
  ASSERT_TRUE(yaml);
  auto drives = config::load_drive_config(*yaml);
  ASSERT_TRUE(drives);
  auto bus =
      can::open_bus("caneth:" + std::to_string(port + 1) + "@127.0.0.1:" + std::to_string(port));
  ASSERT_TRUE(bus) << bus.error().message;
  gateway::BusMaster master(std::move(*bus), drives->drives, drives->bus.mapping);
  ASSERT_TRUE(master.bring_up(5'000'000'000));
  auto participant = dds::Participant::create(participant_config("perf-gateway", domain, profile));
  ASSERT_TRUE(participant);
  gateway::GatewayConfig config;
  config.rate_hz = kRateHz;
  config.lockstep = true;
  config.expected_controllers = 1;                     // one stand-in writes all four joints
  config.controller_names.fill("perf-gateway-peers");  // ... and says RUNNING
  config.supervisor_name = "perf-gateway-peers";
  config.peer_timeout_s = 10.0;
  gateway::GatewayNode node(**participant, master, config);
  ASSERT_TRUE(node.configure());
  node.start();
  for (int i = 0; i < kWarmUp; ++i) {
    ASSERT_TRUE(node.cycle()) << "warm-up cycle " << i;
  }
  const auto late_before = node.late_commands();

  // Act
  std::uint64_t allocations = 0;
  bool all_cycled = true;
  {
    CountAllocations counter;
    for (int i = 0; i < kCounted; ++i) {
      all_cycled &= node.cycle();
    }
    allocations = counter.count();
  }

  // Assert
  EXPECT_TRUE(all_cycled);
  EXPECT_EQ(allocations, 0U);
  EXPECT_EQ(node.cycles(), static_cast<std::uint64_t>(kWarmUp + kCounted));
  EXPECT_EQ(node.late_commands(), late_before);
  node.finish();
  kill(peers, SIGTERM);
  int status = -1;
  ASSERT_EQ(waitpid(peers, &status, 0), peers);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)  // every drive was enabled
      << "stand-in status " << status;
  sim.stop();
}

}  // namespace
}  // namespace mrac::test
