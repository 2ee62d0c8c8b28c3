// Rogue participants against a secured system (docs/security.md): each tries to write
// JointCommands of 4.9 V for joint 2 for 2 s. "Rejected" means the gateway never applies them:
// the rogue gets no participant or writer, or its writer matches no reader, or (when DDS lets
// it through) the gateway counts it as rejected; joint 2's applied voltage stays that of its
// controller, and the supervisor never stops the arm.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <regex>
#include <thread>

#include "fault_run.hpp"
#include "mrac/common/clock.hpp"
#include "security_pki.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;

struct RogueResult {
  int participants = -1, matched = -1;
  double states = -1, written = -1;
  double rejected = NAN;       ///< growth of joint 2's rejected commands (drives_1_: 0-based)
  double foreign = NAN;        ///< of them, from a writer that is not joint 2's controller
  double max_voltage_v = NAN;  ///< joint 2's largest |applied voltage| in the window
  bool stopped = false;        ///< a SafetyState other than RUNNING in the window
  int exit_code = -1;
  std::string output;
};

// A secured run at 100 Hz, the rogue once it is RUNNING, then the recording.
// `created`: the rogue's participant can be made (an expired certificate cannot).
// `first`: runs once the system is RUNNING, before the rogue (given the run and the PKI).
RogueResult run_rogue(const std::string& name, unsigned salt, std::vector<std::string> rogue,
                      bool created = true,
                      const std::function<void(const FaultRun&, const std::string&)>& first = {}) {
  const std::string pki = security_pki();
  FaultRun run(
      {name, {"--law", "mrac", "--duration", "200", "--rate", "100", "--secure", pki}, salt});
  EXPECT_TRUE(run.wait_for_state(2, 90s)) << "the secured system never reached RUNNING";
  std::this_thread::sleep_for(2s);
  if (first) {
    first(run, pki);
  }
  for (auto& arg : rogue) {
    arg = std::regex_replace(arg, std::regex("\\$PKI"), pki);
  }
  rogue.insert(rogue.end(), {"--duration-s", "2", "--voltage", "4.9"});
  const auto from = static_cast<double>(realtime_ns());
  const auto r = run.tool("security_rogue", rogue, 40s);
  const auto to = static_cast<double>(realtime_ns());
  std::this_thread::sleep_for(500ms);
  EXPECT_TRUE(run.finish().has_value());

  RogueResult out;
  std::smatch m;
  if (std::regex_search(r.output, m,
                        std::regex("ROGUE participants=(\\d+) states=(\\d+) matched=(-?\\d+) "
                                   "written=(\\d+)"))) {
    out.participants = std::stoi(m[1]);
    out.states = std::stod(m[2]);
    out.matched = std::stoi(m[3]);
    out.written = std::stod(m[4]);
  }
  out.exit_code = r.exit_code;
  out.output = r.output;
  if (created) {
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_GE(out.written, 100.0) << "the rogue did not write: " << r.output;
  }

  const auto gateway = run.rows("GatewayStatus");
  const auto growth = [&](const std::string& field) {
    double before = NAN;
    double after = NAN;
    for (const auto& row : gateway) {
      const double t = row.at("receive_ns");
      if (t < from) {
        before = row.at(field);
      } else if (t <= to + 3e8) {
        after = row.at(field);
      }
    }
    return after - before;
  };
  out.rejected = growth("drives_1_rejected_commands");
  out.foreign = growth("drives_1_foreign_commands");
  out.max_voltage_v = 0.0;
  for (const auto& row : of_joint(run.rows("JointState"), 2)) {
    if (row.at("receive_ns") >= from && row.at("receive_ns") <= to + 3e8) {
      out.max_voltage_v = std::max(out.max_voltage_v, std::abs(row.at("applied_voltage_v")));
    }
  }
  for (const auto& row : run.rows("SafetyState")) {
    if (row.at("stamp_ns") >= from && row.at("stamp_ns") <= to + 3e8 && row.at("state") != 2.0) {
      out.stopped = true;
    }
  }
  report(name, "rogue_matched_readers", out.matched, "count");
  report(name, "rogue_states_read", out.states, "count");
  report(name, "rogue_commands_written", out.written, "count");
  report(name, "gateway_rejected_commands", out.rejected, "count");
  report(name, "gateway_foreign_commands", out.foreign, "count");
  report(name, "joint2_max_applied_voltage", out.max_voltage_v, "V");
  return out;
}

// The arm moves as without the rogue: no 4.9 V on joint 2, no stop.
void expect_motion_unaffected(const RogueResult& r) {
  EXPECT_LT(r.max_voltage_v, 2.0) << "the rogue's 4.9 V reached joint 2's drive";
  EXPECT_FALSE(r.stopped) << "the supervisor left RUNNING during the rogue's window";
}

// Never matched: no reader of the system took its writer, so the gateway saw nothing.
void expect_never_matched(const RogueResult& r) {
  EXPECT_EQ(r.matched, 0) << "a reader matched the rogue's JointCommand writer";
  EXPECT_EQ(r.rejected, 0.0) << "its commands reached the gateway";
  expect_motion_unaffected(r);
}

TEST(SecurityRogue, ANoCertificateParticipantIsNeverMatched) {
  const auto r = run_rogue("security_rogue_no_cert", 61, {"--name", "mrac-joint-2"});
  EXPECT_EQ(r.states, 0.0) << "an unauthenticated participant read JointState";
  expect_never_matched(r);
}

TEST(SecurityRogue, BACertificateOfAnotherCaIsNeverMatched) {
  const auto r = run_rogue("security_rogue_other_ca", 62,
                           {"--name", "mrac-joint-2", "--secure", "$PKI/rogue/other_ca",
                            "--security-role", "joint2", "--state-partition-joint", "2"});
  EXPECT_EQ(r.states, 0.0) << "a participant of another CA read JointState";
  expect_never_matched(r);
}

// The monitor's identity may read everything and write nothing: its own participant refuses
// to make the JointCommand writer (the local half of the permission check).
TEST(SecurityRogue, CAValidIdentityWithoutJointCommandPermissionGetsNoWriter) {
  const auto r = run_rogue(
      "security_rogue_no_permission", 63,
      {"--name", "mrac-joint-2", "--secure", "$PKI", "--security-role", "monitor"}, false);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("cannot create the DDS entities"), std::string::npos) << r.output;
  EXPECT_EQ(r.rejected, 0.0) << "commands reached the gateway";
  expect_motion_unaffected(r);
}

// Joint 1's identity (and name: the gateway's name check alone would not stop it) writing into
// joint 2's partition: its permissions allow partition joint1 only, so no writer.
TEST(SecurityRogue, DJoint1IdentityGetsNoWriterInJoint2Partition) {
  const auto r =
      run_rogue("security_rogue_joint1_in_2", 64,
                {"--name", "mrac-joint-2", "--secure", "$PKI", "--security-role", "joint1",
                 "--state-partition-joint", "1", "--joint-id", "2", "--partition-joint", "2"},
                false);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("cannot create the DDS entities"), std::string::npos) << r.output;
  EXPECT_EQ(r.rejected, 0.0) << "commands reached the gateway";
  expect_motion_unaffected(r);
}

// The same identity makes its writer in partition joint1, then moves it to joint2 (set_qos on
// the publisher): the system's half of the permission check (the gateway's
// check_remote_datawriter on the writer's new partitions) keeps it from the gateway's joint-2
// reader. Until the gateway has processed the move, its joint-1 reader may still get a few of
// the joint_id 2 commands: rejected as foreign. Had one reached the joint-2 reader (named
// mrac-joint-2), it would count as a second controller (rejected, not foreign) and stop the arm.
TEST(SecurityRogue, DJoint1WriterMovedIntoJoint2PartitionNeverReachesTheGateway) {
  const auto r = run_rogue(
      "security_rogue_joint1_moved", 67,
      {"--name", "mrac-joint-2", "--secure", "$PKI", "--security-role", "joint1",
       "--state-partition-joint", "1", "--partition-joint", "1", "--repartition-joint", "2"});
  EXPECT_NE(r.output.find("ROGUE moved to joint2"), std::string::npos) << r.output;
  EXPECT_EQ(r.rejected, r.foreign) << "a joint 2 command of joint 1's identity reached the "
                                      "gateway's joint-2 reader";
  expect_motion_unaffected(r);
}

// Joint 1's identity writing joint_id 2 in its own partition, named as joint 2's controller:
// DDS allows the writer, the gateway's joint-1 reader gets it, rejects it (joint_id 2 in
// partition joint1) and counts it.
TEST(SecurityRogue, DJoint1IdentityWithJointId2IsRejectedAndCountedByTheGateway) {
  const auto r =
      run_rogue("security_rogue_joint_id_2", 65,
                {"--name", "mrac-joint-2", "--secure", "$PKI", "--security-role", "joint1",
                 "--state-partition-joint", "1", "--joint-id", "2", "--partition-joint", "1"});
  EXPECT_GT(r.states, 0.0) << "joint 1's identity reads JointState in partition joint1";
  EXPECT_GT(r.matched, 0) << "joint 1's identity may write in partition joint1";
  EXPECT_GT(r.rejected, 10.0) << "the gateway did not count the wrong joint_id";
  expect_motion_unaffected(r);
}

// Fast DDS refuses to make a participant of an expired identity (validate_local_identity), so
// the rogue never gets on the wire; the system's side of the check (the handshake verifies the
// remote certificate the same way) cannot be reached with an unpatched library.
TEST(SecurityRogue, EAnExpiredCertificateGetsNoParticipant) {
  const auto r = run_rogue("security_rogue_expired", 66,
                           {"--name", "mrac-joint-2", "--secure", "$PKI/rogue/expired",
                            "--security-role", "joint2", "--state-partition-joint", "2"},
                           false);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("DDS Security role 'joint2'"), std::string::npos) << r.output;
  EXPECT_EQ(r.rejected, 0.0) << "commands reached the gateway";
  expect_motion_unaffected(r);
}

// The ROS 2 bridge's identity (the ros2_bridge row: publishes rt/* and MotionRequest,
// subscribes rt/* and JointState). Allowed: mrac-ros2-bridge runs secured with it, every entity
// it makes (a JointState reader, the rt/joint_states and rt/mrac/joint_states writers, a
// MotionRequest writer, an rt/mrac/motion_request reader) is permitted, and it bridges the
// gateway's JointState to rt/joint_states (it publishes only once it has all four joints).
// Refused: the same identity gets no JointCommand writer (the rogue, named as the bridge).
TEST(SecurityRogue, FTheRos2BridgeIdentityBridgesJointStateButGetsNoJointCommandWriter) {
  const auto bridge_runs = [](const FaultRun& run, const std::string& pki) {
    const std::string log = run.out() + "/ros2_bridge.log";
    auto bridge = ChildProcess::start(
        {bin_path("mrac-ros2-bridge"), "--secure", pki, "--domain", std::to_string(run.domain())},
        log);
    std::this_thread::sleep_for(10s);  // its PKI-DH handshakes with the system's participants
    EXPECT_TRUE(bridge.running()) << "mrac-ros2-bridge ended early: " << read_file(log);
    EXPECT_EQ(bridge.stop(), 0) << read_file(log);
    std::smatch m;
    const std::string text = read_file(log);
    ASSERT_TRUE(std::regex_search(text, m, std::regex("stopped: (\\d+) messages published")))
        << text;
    report("security_ros2_bridge", "ros2_joint_states_published", std::stod(m[1]), "count");
    EXPECT_GT(std::stod(m[1]), 0.0) << "the bridge read no JointState of all four joints: " << text;
  };
  const auto r = run_rogue(
      "security_rogue_ros2_bridge", 68,
      {"--name", "mrac-ros2-bridge", "--secure", "$PKI", "--security-role", "ros2_bridge"}, false,
      bridge_runs);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("cannot create the DDS entities: the JointCommand writer"),
            std::string::npos)
      << "the ros2_bridge identity got a JointCommand writer (or no JointState reader): "
      << r.output;
  EXPECT_EQ(r.rejected, 0.0) << "commands reached the gateway";
  expect_motion_unaffected(r);
}

}  // namespace
}  // namespace mrac::test
