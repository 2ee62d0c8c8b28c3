// The lock-step retry at a joint controller (docs/topics.md, "Cycle pairing"), with real DDS in
// this process: a re-sent JointState k it already answered is answered with the same
// JointCommand again (a lost command no longer stalls the cycle), and its law does not step
// again; the planner's re-sent setpoint is ignored, not rejected. A twin node fed the same
// samples without the re-sends is the reference.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

#include "joint_node.hpp"
#include "mrac/common/clock.hpp"
#include "mrac/config/control_config.hpp"
#include "mrac/dds/subscriber.hpp"
#include "mrac/service/dds_setup.hpp"
#include "process.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;

constexpr double kRateHz = 100.0;

/// The JointCommands of one joint's partition, as they arrive.
class CommandLog {
 public:
  CommandLog(dds::Participant& participant, int joint) {
    dds::SubscriberCallbacks<msg::JointCommand> on_command;
    on_command.on_sample = [this](const msg::JointCommand& c, const dds::SampleMeta&) {
      std::lock_guard lock(mutex_);
      commands_.push_back(c);
    };
    auto qos = dds::loop_qos(std::chrono::milliseconds(10));
    qos.partition = dds::joint_partition(joint);
    reader_ =
        std::move(dds::Subscriber<msg::JointCommand>::create(participant, qos, on_command).value());
  }
  bool matched() const { return reader_->stats().matched > 0; }
  std::vector<msg::JointCommand> of_seq(std::uint64_t seq) {
    std::lock_guard lock(mutex_);
    std::vector<msg::JointCommand> out;
    for (const auto& c : commands_) {
      if (c.seq() == seq) {
        out.push_back(c);
      }
    }
    return out;
  }
  /// Waits until `count` commands of `seq` arrived.
  bool wait_for(std::uint64_t seq, std::size_t count) {
    const auto end = std::chrono::steady_clock::now() + 5s;
    while (of_seq(seq).size() < count && std::chrono::steady_clock::now() < end) {
      std::this_thread::sleep_for(1ms);
    }
    return of_seq(seq).size() >= count;
  }

 private:
  std::mutex mutex_;
  std::vector<msg::JointCommand> commands_;
  std::unique_ptr<dds::Subscriber<msg::JointCommand>> reader_;
};

std::unique_ptr<dds::Participant> participant(const std::string& name, unsigned domain) {
  service::CommonOptions options;
  options.root = MRAC_SOURCE_DIR;
  options.domain_id = domain;
  return std::move(service::make_participant(options, name).value());
}

msg::JointState state(int joint, std::uint64_t seq) {
  const double t_s = static_cast<double>(seq) / kRateHz;
  msg::JointState s;
  s.joint_id(static_cast<std::uint32_t>(joint));
  s.seq(seq);
  s.position_rad(0.19 * std::sin(t_s));
  s.velocity_rad_s(0.19 * std::cos(t_s));
  s.drive_state(4);  // Operation enabled
  s.flags(2);        // every drive enabled: the law runs
  s.stamp_ns(realtime_ns());
  s.sync_stamp_ns(s.stamp_ns());
  return s;
}

msg::JointSetpoint setpoint(int joint, std::uint64_t seq) {
  const double t_s = static_cast<double>(seq) / kRateHz;
  msg::JointSetpoint s;
  s.joint_id(static_cast<std::uint32_t>(joint));
  s.seq(seq);
  s.position_rad(0.2 * std::sin(t_s));
  s.velocity_rad_s(0.2 * std::cos(t_s));
  s.acceleration_rad_s2(-0.2 * std::sin(t_s));
  s.stamp_ns(realtime_ns());
  return s;
}

TEST(JointNodeLockStep, AReSentJointStateIsAnsweredWithTheSameCommandAndTheLawStepsOnce) {
  const unsigned domain = test_domain_id(21);
  auto gains =
      config::load_control_config_file(std::string(MRAC_SOURCE_DIR) + "/deploy/control/paper.yaml");
  ASSERT_TRUE(gains) << gains.error().message;
  // Joint 2 gets the re-sends, its twin (joint 3, with joint 2's gains) does not.
  auto node_participant = participant("mrac-joint-2", domain);
  auto twin_participant = participant("mrac-joint-3", domain);
  auto gateway_participant = participant("fake-gateway", domain);
  const auto make_node = [&](dds::Participant& p, int joint) {
    joint::JointNodeConfig config;
    config.joint_id = joint;
    config.rate_hz = kRateHz;
    config.lockstep = true;
    auto law = control::JointLaw::create(control::LawId::kMrac, gains->joints[1], 1.0 / kRateHz);
    EXPECT_TRUE(law) << law.error().message;
    auto node = std::make_unique<joint::JointNode>(p, config, std::move(*law));
    EXPECT_TRUE(node->configure());
    return node;
  };
  auto node = make_node(*node_participant, 2);
  auto twin = make_node(*twin_participant, 3);
  CommandLog commands(*gateway_participant, 2);
  CommandLog twin_commands(*gateway_participant, 3);
  for (int i = 0; i < 1000 && !(commands.matched() && twin_commands.matched()); ++i) {
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_TRUE(commands.matched() && twin_commands.matched());

  const dds::SampleMeta gateway{0, 0, 0x6a7e, 0};
  const dds::SampleMeta planner{0, 0, 0x91a2, 0};
  const auto cycle = [&](std::uint64_t seq) {
    for (auto [n, joint] : {std::pair{node.get(), 2}, {twin.get(), 3}}) {
      n->on_setpoint(setpoint(joint, seq), planner);
      n->on_state(state(joint, seq), gateway);
    }
  };
  constexpr std::uint64_t kSeq = 20;
  for (std::uint64_t seq = 1; seq <= kSeq; ++seq) {
    cycle(seq);
  }
  ASSERT_TRUE(commands.wait_for(kSeq, 1));
  const msg::JointCommand first = commands.of_seq(kSeq).front();
  const auto before = node->counters();

  // Act: JointState kSeq again (the gateway's retry), and setpoint kSeq + 1 twice (the
  // planner's answer to it).
  auto again = state(2, kSeq);
  node->on_state(again, gateway);
  ASSERT_TRUE(commands.wait_for(kSeq, 2)) << "no command for the re-sent JointState";
  node->on_setpoint(setpoint(2, kSeq + 1), planner);
  node->on_setpoint(setpoint(2, kSeq + 1), planner);
  twin->on_setpoint(setpoint(3, kSeq + 1), planner);
  node->on_state(state(2, kSeq + 1), gateway);
  twin->on_state(state(3, kSeq + 1), gateway);
  ASSERT_TRUE(commands.wait_for(kSeq + 1, 1));
  ASSERT_TRUE(twin_commands.wait_for(kSeq + 1, 1));

  // Assert: the same command again, then the next cycle as if nothing had been re-sent.
  const msg::JointCommand copy = commands.of_seq(kSeq).back();
  EXPECT_EQ(copy.voltage_v(), first.voltage_v());
  EXPECT_EQ(copy.writer_seq(), first.writer_seq());
  EXPECT_EQ(copy.status_bits(), first.status_bits());
  EXPECT_GE(copy.stamp_ns(), first.stamp_ns());
  EXPECT_NE(first.voltage_v(), 0.0) << "the law ran";
  const auto after = node->counters();
  EXPECT_EQ(after.resent_states, before.resent_states + 1);
  EXPECT_EQ(after.resent_commands, before.resent_commands + 1);
  EXPECT_EQ(after.resent_setpoints, before.resent_setpoints + 1);
  EXPECT_EQ(after.rejected_states, 0U);
  EXPECT_EQ(after.rejected_setpoints, 0U);
  EXPECT_EQ(after.commands_sent, before.commands_sent + 1) << "one new command: cycle kSeq + 1";
  const msg::JointCommand next = commands.of_seq(kSeq + 1).front();
  EXPECT_EQ(next.writer_seq(), first.writer_seq() + 1);
  EXPECT_EQ(next.voltage_v(), twin_commands.of_seq(kSeq + 1).front().voltage_v())
      << "the re-sent JointState stepped the law again";
  EXPECT_EQ(commands.of_seq(kSeq + 1).size(), 1U);
}

TEST(JointNodeLockStep, ADuplicateJointStateOutsideLockStepIsStillRejected) {
  const unsigned domain = test_domain_id(22);
  auto gains =
      config::load_control_config_file(std::string(MRAC_SOURCE_DIR) + "/deploy/control/paper.yaml");
  ASSERT_TRUE(gains) << gains.error().message;
  auto p = participant("mrac-joint-2", domain);
  joint::JointNodeConfig config;
  config.joint_id = 2;
  config.rate_hz = kRateHz;
  auto law = control::JointLaw::create(control::LawId::kMrac, gains->joints[1], 1.0 / kRateHz);
  ASSERT_TRUE(law) << law.error().message;
  joint::JointNode node(*p, config, std::move(*law));
  ASSERT_TRUE(node.configure());
  const dds::SampleMeta gateway{0, 0, 0x6a7e, 0};
  const dds::SampleMeta planner{0, 0, 0x91a2, 0};
  node.on_setpoint(setpoint(2, 1), planner);
  const auto s = state(2, 1);
  node.on_state(s, gateway);
  node.on_state(s, gateway);
  EXPECT_EQ(node.counters().rejected_states, 1U) << "real-time mode: a duplicate seq";
  EXPECT_EQ(node.counters().resent_commands, 0U);
  EXPECT_EQ(node.counters().commands_sent, 1U);
}

}  // namespace
}  // namespace mrac::test
