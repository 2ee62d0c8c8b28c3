// A Cyclone DDS peer (mrac-cyclone-peer, types by Cyclone's idlc from idl/) joins the system
// as a foreign DDS implementation would (docs/topics.md). Loopback only: the peer's settings are
// deploy/dds/cyclonedds-loopback.xml (127.0.0.1, no multicast, unicast peer 127.0.0.1).
#include <gtest/gtest.h>

#include <csignal>
#include <string>
#include <vector>

#include "process.hpp"
#include "system_run.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;

const std::string kSource = MRAC_SOURCE_DIR;
const std::string kCycloneConfig = kSource + "/deploy/dds/cyclonedds-loopback.xml";
const std::string kInterop = "deploy/dds/interop.xml";
const std::string kLoopback = "deploy/dds/loopback.xml";

bool contains(const std::string& text, const std::string& what) {
  return text.find(what) != std::string::npos;
}

RunResult peer(const std::string& dir, unsigned domain, const std::string& log_name,
               std::vector<std::string> args, std::chrono::seconds timeout = 60s) {
  std::vector<std::string> argv{bin_path("mrac-cyclone-peer")};
  argv.insert(argv.end(), args.begin(), args.end());
  argv.insert(argv.end(), {"--domain", std::to_string(domain), "--cyclone-config", kCycloneConfig});
  auto result = run(argv, timeout, dir + "/" + log_name);
  std::printf("--- mrac-cyclone-peer %s\n%s", args.front().c_str(), result.output.c_str());
  return result;
}

// interop.xml differs from loopback.xml in the participant profile only: the QoS presets
// after it are the same text, so the two profiles cannot drift apart.
TEST(Interop, TheInteropProfileHasTheDefaultProfilesQosPresets) {
  const auto presets = [](const std::string& xml) {
    const auto at = xml.find("</participant>");
    return at == std::string::npos ? std::string() : xml.substr(at);
  };
  const std::string loopback = presets(read_file(kSource + "/" + kLoopback));
  ASSERT_FALSE(loopback.empty());
  EXPECT_EQ(presets(read_file(kSource + "/" + kInterop)), loopback);
}

// A supervisor on its own: it reads SafetyCommand and writes SafetyState at 20 Hz.
ChildProcess lone_supervisor(const std::string& dir, unsigned domain, const std::string& profile) {
  return ChildProcess::start(
      {bin_path("mrac-supervisor"), "--domain", std::to_string(domain), "--root", kSource,
       "--dds-profile", profile, "--robot", "deploy/robots/arm4_ideal.yaml", "--rate", "100"},
      dir + "/supervisor.log");
}

// The found defect: under the default profile our readers announce shared-memory locators
// only. A Cyclone SafetyCommand writer matched the supervisor and its stop was silently lost.
// Now it matches no reader of ours (they are in the "mrac.shm" partitions), while a Cyclone
// reader still gets our samples (our writers reach its UDP locator).
TEST(Interop, UnderTheDefaultProfileACycloneWriterMatchesNoneOfOurReaders) {
  const std::string dir = scratch_dir("interop_default_profile");
  const unsigned domain = test_domain_id(71);
  auto supervisor = lone_supervisor(dir, domain, kLoopback);
  const auto probe = peer(dir, domain, "probe.log", {"probe", "--seconds", "4"});
  supervisor.stop();
  ASSERT_EQ(probe.exit_code, 0) << probe.output;
  EXPECT_TRUE(contains(probe.output, "SafetyCommand writer matched readers: 0")) << probe.output;
  EXPECT_TRUE(contains(probe.output, "SafetyState reader matched writers: 1 ")) << probe.output;
  EXPECT_FALSE(contains(probe.output, "samples: 0")) << probe.output;
}

// The other way: with deploy/dds/interop.xml the writer matches and every sample is
// acknowledged, so a match means delivery.
TEST(Interop, UnderTheInteropProfileACycloneWriterMatchesAndIsAcknowledged) {
  const std::string dir = scratch_dir("interop_interop_profile");
  const unsigned domain = test_domain_id(72);
  auto supervisor = lone_supervisor(dir, domain, kInterop);
  const auto probe = peer(dir, domain, "probe.log", {"probe", "--seconds", "4"});
  supervisor.stop();
  ASSERT_EQ(probe.exit_code, 0) << probe.output;
  EXPECT_TRUE(contains(probe.output, "SafetyCommand writer matched readers: 1")) << probe.output;
  EXPECT_TRUE(contains(probe.output, "SafetyCommand acknowledged: yes")) << probe.output;
  EXPECT_TRUE(contains(probe.output, "SafetyState reader matched writers: 1 ")) << probe.output;
}

// The whole system with the launch variable dds_profile=deploy/dds/interop.xml: the peer reads
// every topic and checks the values, moves the arm, stops it and resets it.
TEST(Interop, CycloneReadsEveryTopicMovesTheArmStopsAndResetsIt) {
  SystemRun run({"interop_system",
                 {"--law", "mrac_dr", "--trajectory", "hold", "--duration", "90", "--rate", "100",
                  "--set", "dds_profile=" + kInterop},
                 73});
  const std::string dir = run.out();
  const unsigned domain = run.domain();

  const auto observe = peer(dir, domain, "observe.log",
                            {"observe", "--seconds", "5", "--rate-hz", "100", "--wait-state",
                             "RUNNING", "--timeout-s", "40"});
  EXPECT_EQ(observe.exit_code, 0) << observe.output;
  for (const char* topic : {"JointState:", "JointCommand:", "JointSetpoint:", "ControllerStatus:",
                            "SafetyState:", "GatewayStatus:"}) {
    EXPECT_TRUE(contains(observe.output, topic)) << topic;
  }

  const auto move = peer(dir, domain, "move.log",
                         {"move", "--goal-rad", "0.2,-0.15,0.1,0.25", "--timeout-s", "20",
                          "--tolerance-rad", "0.02", "--wait-state", "RUNNING"});
  EXPECT_EQ(move.exit_code, 0) << move.output;
  EXPECT_TRUE(contains(move.output, "MotionRequest acknowledged by every matched reader: yes"));
  EXPECT_TRUE(contains(move.output, "MotionResult status 2")) << move.output;

  const auto stop = peer(dir, domain, "stop.log",
                         {"safety", "--command", "stop", "--category", "1", "--expect", "STOPPED",
                          "--timeout-s", "10", "--wait-state", "RUNNING", "--min-readers", "3"});
  EXPECT_EQ(stop.exit_code, 0) << stop.output;
  EXPECT_TRUE(contains(stop.output, "state after stop: STOPPED")) << stop.output;

  const auto reset = peer(dir, domain, "reset.log",
                          {"safety", "--command", "reset", "--expect", "RUNNING", "--timeout-s",
                           "20", "--wait-state", "STOPPED", "--min-readers", "3"});
  EXPECT_EQ(reset.exit_code, 0) << reset.output;
  EXPECT_TRUE(contains(reset.output, "state after reset: RUNNING")) << reset.output;

  // mrac-ros2-bridge: ROS 2's sensor_msgs/JointState on rt/joint_states, read by Cyclone
  // under the names and type rmw_cyclonedds uses.
  auto bridge =
      ChildProcess::start({bin_path("mrac-ros2-bridge"), "--domain", std::to_string(domain),
                           "--root", kSource, "--dds-profile", kInterop, "--rate-hz", "50"},
                          dir + "/ros2_bridge.log");
  const auto ros2 =
      peer(dir, domain, "ros2.log", {"ros2-joint-states", "--seconds", "4", "--rate-hz", "50"});
  // A ROS 2-named move request: the bridge forwards it, the planner executes it.
  const auto ros2_move =
      peer(dir, domain, "ros2_move.log",
           {"move", "--via-ros2", "1", "--request-id", "7002", "--goal-rad", "0,0,0,0",
            "--timeout-s", "20", "--tolerance-rad", "0.02", "--wait-state", "RUNNING"});
  EXPECT_EQ(ros2_move.exit_code, 0) << ros2_move.output;
  EXPECT_TRUE(contains(ros2_move.output, "MotionResult status 2")) << ros2_move.output;
  EXPECT_EQ(bridge.stop(), 0) << read_file(dir + "/ros2_bridge.log");
  EXPECT_EQ(ros2.exit_code, 0) << ros2.output;
  EXPECT_TRUE(contains(ros2.output, "rt/joint_states: ")) << ros2.output;

  run.launcher().signal(SIGTERM);
  EXPECT_TRUE(run.launcher().wait_for(30s).has_value()) << run.launch_log();
}

}  // namespace
}  // namespace mrac::test
