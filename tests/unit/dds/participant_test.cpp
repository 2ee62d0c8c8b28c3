// The loopback profile announces only 127.0.0.1 and shared-memory locators (docs/topics.md).
#include "mrac/dds/participant.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

namespace mrac::dds {
namespace {

const std::string kProfile = std::string(MRAC_SOURCE_DIR) + "/deploy/dds/loopback.xml";

std::uint32_t domain_for_test() { return 100U + static_cast<std::uint32_t>(getpid() % 100); }

TEST(Participant, MissingProfileIsAHardError) {
  ParticipantConfig config;
  config.profile_file = "/nonexistent/loopback.xml";
  auto participant = Participant::create(config);
  ASSERT_FALSE(participant.has_value());
  EXPECT_NE(participant.error().message.find("missing or unreadable"), std::string::npos);
}

TEST(Participant, DomainOutOfRangeIsRejected) {
  ParticipantConfig config;
  config.profile_file = kProfile;
  config.domain_id = 300;
  auto participant = Participant::create(config);
  ASSERT_FALSE(participant.has_value());
  EXPECT_NE(participant.error().message.find("out of range"), std::string::npos);
}

TEST(Participant, OwnQosAnnouncesOnlyLoopbackAndNoMulticast) {
  ParticipantConfig config;
  config.profile_file = kProfile;
  config.domain_id = domain_for_test();
  config.name = "locator-self";
  auto participant = Participant::create(config);
  ASSERT_TRUE(participant.has_value()) << participant.error().message;
  const auto locators = (*participant)->announced_locators();
  ASSERT_FALSE(locators.empty());
  for (const auto& l : locators) {
    EXPECT_EQ(l.list.find("multicast"), std::string::npos) << l.list << " " << l.address;
    EXPECT_TRUE(is_loopback_or_shm(l)) << l.list << " " << l.kind << " " << l.address;
  }
}

TEST(Participant, DiscoveredLocatorsAreLoopbackOrSharedMemoryOnly) {
  std::mutex mutex;
  std::condition_variable cv;
  std::optional<DiscoveredParticipant> seen;

  ParticipantConfig observer_config;
  observer_config.profile_file = kProfile;
  observer_config.domain_id = domain_for_test() + 1;
  observer_config.name = "locator-observer";
  observer_config.on_participant_discovered = [&](const DiscoveredParticipant& p) {
    std::lock_guard lock(mutex);
    if (p.name == "locator-announcer" && p.alive) {
      seen = p;
      cv.notify_all();
    }
  };
  auto observer = Participant::create(observer_config);
  ASSERT_TRUE(observer.has_value()) << observer.error().message;

  ParticipantConfig announcer_config;
  announcer_config.profile_file = kProfile;
  announcer_config.domain_id = observer_config.domain_id;
  announcer_config.name = "locator-announcer";
  auto announcer = Participant::create(announcer_config);
  ASSERT_TRUE(announcer.has_value()) << announcer.error().message;

  std::unique_lock lock(mutex);
  ASSERT_TRUE(cv.wait_for(lock, std::chrono::seconds(20), [&] { return seen.has_value(); }))
      << "the observer never discovered the announcer over the loopback profile";
  bool saw_metatraffic_unicast = false;
  bool saw_default_unicast = false;
  // User data: one shared-memory locator of this host (mrac.user_data_transport = shm), whose
  // host id Fast DDS also puts in bytes 2-3 of every GUID prefix it makes here. (Fast DDS
  // filters a same-host participant's default locators down to SHM by itself, but not the
  // locators of its endpoints: DdsTwoProcess.SamplesGoOverSharedMemory... checks the wire.)
  std::vector<AnnouncedLocator> user_data;
  for (const auto& l : seen->locators) {
    if (l.list == "default_unicast") {
      user_data.push_back(l);
    }
  }
  ASSERT_EQ(user_data.size(), 1U) << "one user-data locator, not one per transport";
  EXPECT_EQ(user_data[0].kind, "SHM");
  char host_id[8];
  std::snprintf(host_id, sizeof(host_id), "U:%02x%02x", seen->guid_prefix_bytes[2],
                seen->guid_prefix_bytes[3]);
  EXPECT_EQ(user_data[0].address, host_id);
  EXPECT_GT(user_data[0].port, 0U) << "Fast DDS filled in the well-known port";
  for (const auto& l : seen->locators) {
    EXPECT_EQ(l.list.find("multicast"), std::string::npos)
        << "multicast locator announced: " << l.kind << " " << l.address << ":" << l.port;
    EXPECT_TRUE(is_loopback_or_shm(l)) << l.list << " " << l.kind << " " << l.address;
    saw_metatraffic_unicast |= l.list == "metatraffic_unicast";
    saw_default_unicast |= l.list == "default_unicast";
  }
  EXPECT_TRUE(saw_metatraffic_unicast);
  EXPECT_TRUE(saw_default_unicast);
}

}  // namespace
}  // namespace mrac::dds
