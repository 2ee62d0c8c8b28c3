#pragma once
/// What discovery tells about other participants, in plain types.
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/rtps/common/Locator.h>

namespace mrac::dds {

/// One locator with the list it was announced in.
struct AnnouncedLocator {
  std::string list;     ///< "metatraffic_unicast", "metatraffic_multicast", "default_unicast",
                        ///< "default_multicast"
  std::string kind;     ///< "UDPv4", "UDPv6", "TCPv4", "TCPv6", "SHM", "other"
  std::string address;  ///< dotted IPv4 for UDPv4/TCPv4; for SHM 'U' or 'M' and the host id,
                        ///< e.g. "U:78fd"
  std::uint32_t port = 0;
};

struct DiscoveredParticipant {
  std::string name;
  std::string guid_prefix;
  std::array<std::uint8_t, 12> guid_prefix_bytes{};  ///< also the first 12 bytes of its readers'
                                                     ///< and writers' instance handles
  bool alive = true;  ///< false when it left or its lease expired
  std::vector<AnnouncedLocator> locators;
};

/// Converts one Fast DDS locator.
AnnouncedLocator describe_locator(const std::string& list,
                                  const eprosima::fastrtps::rtps::Locator_t& locator);

/// True for a locator on loopback (127.0.0.1) or shared memory.
bool is_loopback_or_shm(const AnnouncedLocator& locator);

class DiscoveryListener : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  explicit DiscoveryListener(std::function<void(const DiscoveredParticipant&)> callback);
  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;

 private:
  std::function<void(const DiscoveredParticipant&)> callback_;
};

}  // namespace mrac::dds
