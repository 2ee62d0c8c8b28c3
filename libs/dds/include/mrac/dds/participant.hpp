#pragma once
/// One DDS participant per process, created from the project's XML profile.
/// A missing, unreadable or invalid profile is a hard error: Fast DDS would otherwise fall
/// back silently to its builtin transports, multicast included.
#include <array>
#include <cstdint>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/ContentFilteredTopic.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "mrac/common/error.hpp"
#include "mrac/dds/discovery.hpp"
#include "mrac/dds/named_peers.hpp"
#include "mrac/dds/qos.hpp"
#include "mrac/dds/security.hpp"

namespace mrac::dds {

inline constexpr const char* kParticipantProfile = "mrac_participant";
inline constexpr std::uint32_t kMaxDomainId = 232;

struct ParticipantConfig {
  std::string profile_file;  ///< DDS XML profile, e.g. deploy/dds/loopback.xml
  std::uint32_t domain_id = 0;
  std::string name;  ///< participant name seen by monitors, e.g. "mrac-joint-2"
  /// DDS Security (docs/security.md): this participant authenticates with the role's identity
  /// and is held to its permissions; writers and readers then never use data-sharing (it
  /// does not work with security). nullopt: no security.
  std::optional<SecurityFiles> security;
  /// Called from a Fast DDS thread for every participant discovered (not our own).
  std::function<void(const DiscoveredParticipant&)> on_participant_discovered;
};

class Participant {
 public:
  static Result<std::unique_ptr<Participant>> create(ParticipantConfig config);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  /// The topic `name` of `TypeSupport` (registered once per participant).
  Result<eprosima::fastdds::dds::Topic*> topic(const std::string& name,
                                               eprosima::fastdds::dds::TypeSupport type);

  /// A content-filtered view of `topic_name`: the reader then sees only the matching samples.
  /// `filter_class` empty is Fast DDS's SQL filter (needs a TypeObject, which our types do not
  /// have); kJointFilterClass is ours (joint_filter.hpp), registered on every participant.
  Result<eprosima::fastdds::dds::TopicDescription*> filtered_topic(
      const std::string& topic_name, eprosima::fastdds::dds::TypeSupport type,
      const std::string& expression, const std::vector<std::string>& parameters,
      const std::string& filter_class = {});

  /// Writer/reader QoS of a preset from the profile, with the deadline and lease applied.
  Result<eprosima::fastdds::dds::DataWriterQos> writer_qos(const TopicQos& qos) const;
  Result<eprosima::fastdds::dds::DataReaderQos> reader_qos(const TopicQos& qos) const;

  eprosima::fastdds::dds::Publisher* publisher() { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() { return subscriber_; }
  /// The DDS publisher / subscriber entity of a partition (TopicQos::partition), made once.
  Result<eprosima::fastdds::dds::Publisher*> publisher(const std::string& partition);
  Result<eprosima::fastdds::dds::Subscriber*> subscriber(const std::string& partition);
  eprosima::fastdds::dds::DomainParticipant* native() { return participant_; }
  const ParticipantConfig& config() const { return config_; }
  /// The name of a discovered (alive) participant by its GUID prefix, or "" when unknown.
  std::string participant_name(const std::array<std::uint8_t, 12>& guid_prefix) const;

  /// The alive participants named `name`, kept up to date by discovery (including those
  /// discovered before this call). Set-up; the result lives as long as this participant.
  const NamedPeers& watch_name(const std::string& name);
  /// Every alive participant discovered so far, whatever its name: a sample whose writer is
  /// not in it came before its participant's discovery was reported (a race at start-up).
  const NamedPeers& known_peers() const noexcept { return known_; }

  /// Locators this participant announces (metatraffic and default, unicast and multicast).
  std::vector<AnnouncedLocator> announced_locators() const;

 private:
  explicit Participant(ParticipantConfig config);
  eprosima::fastdds::dds::PublisherQos publisher_qos(const std::string& partition) const;
  eprosima::fastdds::dds::SubscriberQos subscriber_qos(const std::string& partition) const;

  ParticipantConfig config_;
  /// The profile's mrac.user_data_transport is "shm": readers in the namespaced partitions
  /// (src/user_data_locator.hpp reader_partitions).
  bool shm_user_data_ = false;
  std::unique_ptr<DiscoveryListener> listener_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex topics_mutex_;  // set-up only
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
  std::map<std::string, eprosima::fastdds::dds::ContentFilteredTopic*> filtered_;
  std::map<std::string, eprosima::fastdds::dds::Publisher*> partition_publishers_;
  std::map<std::string, eprosima::fastdds::dds::Subscriber*> partition_subscribers_;
  mutable std::mutex names_mutex_;  // discovery thread vs. set-up/CLI readers
  std::map<std::array<std::uint8_t, 12>, std::string> names_;
  std::vector<std::unique_ptr<NamedPeers>> watched_;  // guarded by names_mutex_
  NamedPeers known_{""};
};

}  // namespace mrac::dds
