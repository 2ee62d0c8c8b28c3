// Joint partitions (TopicQos::partition): a joint's reader gets that joint's writer only, while
// a reader in the default partition (recorder, supervisor, DDS tools) still gets every writer.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "mrac/dds/publisher.hpp"
#include "mrac/dds/subscriber.hpp"

namespace mrac::dds {
namespace {

using namespace std::chrono_literals;

TEST(JointPartition, AJointReaderGetsItsJointWriterAndADefaultReaderGetsAll) {
  EXPECT_EQ(joint_partition(3), "joint3");
  ParticipantConfig config;
  config.profile_file = std::string(MRAC_SOURCE_DIR) + "/deploy/dds/loopback.xml";
  config.domain_id = 100U + static_cast<std::uint32_t>((getpid() + 53) % 100);
  config.name = "partition-test";
  auto participant = Participant::create(config);
  ASSERT_TRUE(participant.has_value()) << participant.error().message;

  std::mutex mutex;
  std::map<std::string, std::map<std::uint32_t, int>> seen;  // reader -> joint_id -> samples
  auto reader = [&](const std::string& name, const std::string& partition) {
    SubscriberCallbacks<msg::JointState> callbacks;
    callbacks.on_sample = [&seen, &mutex, name](const msg::JointState& s, const SampleMeta&) {
      std::lock_guard lock(mutex);
      ++seen[name][s.joint_id()];
    };
    TopicQos qos{QosPreset::kStatus, {}, {}, partition};
    auto r = Subscriber<msg::JointState>::create(**participant, qos, callbacks);
    EXPECT_TRUE(r.has_value()) << r.error().message;
    return std::move(*r);
  };
  auto joint2 = reader("joint2", joint_partition(2));
  auto everything = reader("default", "");

  std::vector<std::unique_ptr<Publisher<msg::JointState>>> writers;
  for (int id = 1; id <= 3; ++id) {
    auto w = Publisher<msg::JointState>::create(
        **participant, TopicQos{QosPreset::kStatus, {}, {}, joint_partition(id)});
    ASSERT_TRUE(w.has_value()) << w.error().message;
    writers.push_back(std::move(*w));
  }
  ASSERT_TRUE(writers[1]->wait_for_matched(2, 10s)) << "joint2's writer: both readers";
  ASSERT_TRUE(writers[0]->wait_for_matched(1, 10s));
  ASSERT_TRUE(writers[2]->wait_for_matched(1, 10s));
  std::this_thread::sleep_for(200ms);
  EXPECT_EQ(writers[0]->matched(), 1) << "joint1's writer: the default reader only";
  for (int round = 0; round < 5; ++round) {
    for (std::uint32_t id = 1; id <= 3; ++id) {
      msg::JointState s;
      s.joint_id(id);
      s.seq(static_cast<std::uint64_t>(round + 1));
      ASSERT_TRUE(writers[id - 1]->write(s));
    }
    std::this_thread::sleep_for(20ms);
  }
  const auto end = std::chrono::steady_clock::now() + 5s;
  while (std::chrono::steady_clock::now() < end) {
    {
      std::lock_guard lock(mutex);
      if (seen["default"][1] + seen["default"][2] + seen["default"][3] >= 15) {
        break;
      }
    }
    std::this_thread::sleep_for(10ms);
  }
  std::this_thread::sleep_for(100ms);
  std::lock_guard lock(mutex);
  EXPECT_EQ(seen["joint2"][2], 5);
  EXPECT_EQ(seen["joint2"][1] + seen["joint2"][3], 0);
  for (std::uint32_t id = 1; id <= 3; ++id) {
    EXPECT_EQ(seen["default"][id], 5) << "joint " << id;
  }
}

}  // namespace
}  // namespace mrac::dds
