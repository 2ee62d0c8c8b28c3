// The joint content filter: reads the joint_id from CDR without a TypeObject, validates its
// expression and parameter, and, between two participants, delivers one joint's samples (plus
// out-of-range ids, for the reader to reject and count).
#include "mrac/dds/joint_filter.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include <fastdds/dds/core/StackAllocatedSequence.hpp>

#include "mrac/dds/publisher.hpp"
#include "mrac/dds/subscriber.hpp"

namespace mrac::dds {
namespace {

using eprosima::fastrtps::types::ReturnCode_t;

TEST(JointFilter, ReadsTheFirstMemberInBothByteOrders) {
  const std::array<std::uint8_t, 8> le = {0x00, 0x01, 0, 0, 0x03, 0, 0, 0};
  const std::array<std::uint8_t, 8> be = {0x00, 0x00, 0, 0, 0, 0, 0, 0x02};
  EXPECT_EQ(payload_joint_id(le.data(), le.size()), 3U);
  EXPECT_EQ(payload_joint_id(be.data(), be.size()), 2U);
}

TEST(JointFilter, ShortOrUnknownPayloadsAreNotRead) {
  const std::array<std::uint8_t, 8> parameter_list = {0x00, 0x03, 0, 0, 1, 0, 0, 0};
  const std::array<std::uint8_t, 6> short_payload = {0x00, 0x01, 0, 0, 1, 0};
  EXPECT_FALSE(payload_joint_id(parameter_list.data(), parameter_list.size()));
  EXPECT_FALSE(payload_joint_id(short_payload.data(), short_payload.size()));
  EXPECT_FALSE(payload_joint_id(nullptr, 8));
}

TEST(JointFilter, FactoryAcceptsOnlyItsExpressionAndAJointOneToFour) {
  auto& factory = JointFilterFactory::instance();
  const auto create = [&](const char* cls, const char* expression, const char* parameter) {
    eprosima::fastdds::dds::StackAllocatedSequence<const char*, 1> params;
    params.length(1);
    params[0] = parameter;
    eprosima::fastdds::dds::IContentFilter* instance = nullptr;
    const auto rc = factory.create_content_filter(cls, "JointState", nullptr, expression, params,
                                                  instance);
    const std::uint32_t id =
        instance != nullptr ? static_cast<JointFilter*>(instance)->joint_id() : 0U;
    if (instance != nullptr) {
      factory.delete_content_filter(kJointFilterClass, instance);
    }
    return std::make_pair(rc, id);
  };
  EXPECT_EQ(create(kJointFilterClass, kJointFilterExpression, "3"),
            std::make_pair(ReturnCode_t(ReturnCode_t::RETCODE_OK), 3U));
  for (const char* bad : {"0", "5", "-1", "2x", ""}) {
    EXPECT_EQ(create(kJointFilterClass, kJointFilterExpression, bad).first,
              ReturnCode_t::RETCODE_BAD_PARAMETER)
        << bad;
  }
  EXPECT_EQ(create(kJointFilterClass, "joint_id > %0", "2").first,
            ReturnCode_t::RETCODE_BAD_PARAMETER);
  EXPECT_EQ(create("OTHER", kJointFilterExpression, "2").first,
            ReturnCode_t::RETCODE_BAD_PARAMETER);
}

TEST(JointFilter, AFilteredReaderGetsItsJointAndOutOfRangeIdsOnly) {
  const std::string profile = std::string(MRAC_SOURCE_DIR) + "/deploy/dds/loopback.xml";
  const auto domain = 100U + static_cast<std::uint32_t>((getpid() + 37) % 100);
  auto make = [&](const char* name) {
    ParticipantConfig config;
    config.profile_file = profile;
    config.domain_id = domain;
    config.name = name;
    auto p = Participant::create(config);
    EXPECT_TRUE(p.has_value()) << p.error().message;
    return std::move(*p);
  };
  auto writer_side = make("filter-writer");
  auto reader_side = make("filter-reader");
  const TopicQos qos{QosPreset::kStatus, {}, {}, {}};
  std::mutex mutex;
  std::multiset<std::uint32_t> seen;
  SubscriberCallbacks<msg::JointState> callbacks;
  callbacks.on_sample = [&](const msg::JointState& s, const SampleMeta&) {
    std::lock_guard lock(mutex);
    seen.insert(s.joint_id());
  };
  auto reader = Subscriber<msg::JointState>::create(*reader_side, qos, callbacks, joint_filter(2));
  ASSERT_TRUE(reader.has_value()) << reader.error().message;
  auto writer = Publisher<msg::JointState>::create(*writer_side, qos);
  ASSERT_TRUE(writer.has_value()) << writer.error().message;
  ASSERT_TRUE((*writer)->wait_for_matched(1, std::chrono::seconds(10)));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  for (int round = 0; round < 5; ++round) {
    for (std::uint32_t id : {1U, 2U, 3U, 4U, 7U}) {
      msg::JointState s;
      s.joint_id(id);
      s.seq(static_cast<std::uint64_t>(round + 1));
      ASSERT_TRUE((*writer)->write(s));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (std::chrono::steady_clock::now() < end) {
    {
      std::lock_guard lock(mutex);
      if (seen.size() >= 10) {
        break;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  std::lock_guard lock(mutex);
  EXPECT_EQ(seen.count(2U), 5U);
  EXPECT_EQ(seen.count(7U), 5U);
  EXPECT_EQ(seen.count(1U) + seen.count(3U) + seen.count(4U), 0U);
}

}  // namespace
}  // namespace mrac::dds
