#include "mrac/dds/discovery.hpp"

#include <algorithm>
#include <sstream>

#include <fastdds/rtps/participant/ParticipantDiscoveryInfo.h>
#include <fastrtps/utils/IPLocator.h>

namespace mrac::dds {

using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;

AnnouncedLocator describe_locator(const std::string& list, const Locator_t& locator) {
  AnnouncedLocator out;
  out.list = list;
  out.port = locator.port;
  switch (locator.kind) {
    case LOCATOR_KIND_UDPv4:
      out.kind = "UDPv4";
      out.address = IPLocator::toIPv4string(locator);
      break;
    case LOCATOR_KIND_TCPv4:
      out.kind = "TCPv4";
      out.address = IPLocator::toIPv4string(locator);
      break;
    case LOCATOR_KIND_UDPv6:
      out.kind = "UDPv6";
      out.address = IPLocator::toIPv6string(locator);
      break;
    case LOCATOR_KIND_TCPv6:
      out.kind = "TCPv6";
      out.address = IPLocator::toIPv6string(locator);
      break;
    case LOCATOR_KIND_SHM: {
      out.kind = "SHM";
      // 'U' (unicast) or 'M' (multicast), then the host id: e.g. "U:78fd".
      static constexpr char kHex[] = "0123456789abcdef";
      out.address = {static_cast<char>(locator.address[0]), ':', kHex[locator.address[1] >> 4],
                     kHex[locator.address[1] & 15], kHex[locator.address[2] >> 4],
                     kHex[locator.address[2] & 15]};
      break;
    }
    default:
      out.kind = "other";
      break;
  }
  return out;
}

bool is_loopback_or_shm(const AnnouncedLocator& locator) {
  return locator.kind == "SHM" || (locator.kind == "UDPv4" && locator.address == "127.0.0.1");
}

DiscoveryListener::DiscoveryListener(std::function<void(const DiscoveredParticipant&)> callback)
    : callback_(std::move(callback)) {}

void DiscoveryListener::on_participant_discovery(
    eprosima::fastdds::dds::DomainParticipant* /*participant*/,
    eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) {
  if (!callback_) {
    return;
  }
  using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
  DiscoveredParticipant out;
  out.name = info.info.m_participantName.to_string();
  std::ostringstream guid;
  guid << info.info.m_guid.guidPrefix;
  out.guid_prefix = guid.str();
  const auto& prefix = info.info.m_guid.guidPrefix.value;
  std::copy(std::begin(prefix), std::end(prefix), out.guid_prefix_bytes.begin());
  out.alive = info.status == Status::DISCOVERED_PARTICIPANT ||
              info.status == Status::CHANGED_QOS_PARTICIPANT;
  for (const auto& l : info.info.metatraffic_locators.unicast) {
    out.locators.push_back(describe_locator("metatraffic_unicast", l));
  }
  for (const auto& l : info.info.metatraffic_locators.multicast) {
    out.locators.push_back(describe_locator("metatraffic_multicast", l));
  }
  for (const auto& l : info.info.default_locators.unicast) {
    out.locators.push_back(describe_locator("default_unicast", l));
  }
  for (const auto& l : info.info.default_locators.multicast) {
    out.locators.push_back(describe_locator("default_multicast", l));
  }
  callback_(out);
}

}  // namespace mrac::dds
