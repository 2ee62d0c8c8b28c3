#include "user_data_locator.hpp"

#include <memory>
#include <mutex>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>

namespace mrac::dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

/// The shared-memory locator Fast DDS 2.9.1 itself announces (SHMLocator::create_locator, not
/// installed): address[0] 'U' for unicast, address[1..2] the host id, which is also bytes 2-3 of
/// every GUID prefix made on this host. Port 0: Fast DDS fills in the participant's well-known
/// user unicast port. participant_test checks the announced address against the GUID prefix;
/// DdsTwoProcess.SamplesGoOverSharedMemory... that samples arrive over it and not over UDP.
eprosima::fastrtps::rtps::Locator_t shm_unicast_locator(const fdds::DomainParticipant& p) {
  eprosima::fastrtps::rtps::Locator_t locator;
  locator.kind = LOCATOR_KIND_SHM;
  locator.port = 0;
  const auto& prefix = p.guid().guidPrefix.value;
  locator.address[0] = 'U';
  locator.address[1] = prefix[2];
  locator.address[2] = prefix[3];
  return locator;
}

bool has_shm_transport(const fdds::DomainParticipantQos& qos) {
  for (const auto& descriptor : qos.transport().user_transports) {
    if (std::dynamic_pointer_cast<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(
            descriptor) != nullptr) {
      return true;
    }
  }
  return false;
}

std::string shm_namespaced(const std::string& partition) {
  return partition.empty() ? std::string(kShmPartition)
                           : std::string(kShmPartition) + "." + partition;
}

}  // namespace

std::vector<std::string> reader_partitions(UserDataTransport transport,
                                           const std::string& partition) {
  if (transport == UserDataTransport::kShm) {
    return {shm_namespaced(partition)};
  }
  return {partition};
}

std::vector<std::string> writer_partitions(UserDataTransport transport,
                                           const std::string& partition) {
  std::vector<std::string> out{""};
  if (!partition.empty()) {
    out.push_back(partition);
  }
  if (transport == UserDataTransport::kShm) {
    out.push_back(shm_namespaced(""));
    if (!partition.empty()) {
      out.push_back(shm_namespaced(partition));
    }
  }
  return out;
}

Result<UserDataTransport> user_data_transport(const fdds::DomainParticipantQos& qos,
                                              const std::string& profile_file) {
  const std::string* value = nullptr;
  for (const auto& property : qos.properties().properties()) {
    if (property.name() == kUserDataTransportProperty) {
      value = &property.value();
    }
  }
  if (value == nullptr || *value == "all") {
    return UserDataTransport::kAll;
  }
  const std::string where = "DDS profile '" + profile_file + "': property " +
                            kUserDataTransportProperty + " = '" + *value + "'";
  if (*value != "shm") {
    return fail(where + " is not one of 'shm', 'all'");
  }
  if (!has_shm_transport(qos)) {
    return fail(where + " needs a SHM transport in userTransports");
  }
  if (!qos.wire_protocol().default_unicast_locator_list.empty()) {
    return fail(where + " conflicts with the profile's defaultUnicastLocatorList");
  }
  return UserDataTransport::kShm;
}

Result<fdds::DomainParticipant*> create_participant(fdds::DomainId_t domain,
                                                    fdds::DomainParticipantQos qos,
                                                    UserDataTransport transport,
                                                    fdds::DomainParticipantListener* listener) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (transport == UserDataTransport::kAll) {
    auto* p = factory->create_participant(domain, qos, listener, fdds::StatusMask::none());
    if (p == nullptr) {
      return fail("Fast DDS refused the participant");
    }
    return p;
  }
  fdds::DomainParticipant* p = nullptr;
  {
    // Autoenable is factory-wide: switched off just for this creation.
    static std::mutex factory_mutex;
    std::lock_guard lock(factory_mutex);
    fdds::DomainParticipantFactoryQos saved;
    factory->get_qos(saved);
    fdds::DomainParticipantFactoryQos disabled = saved;
    disabled.entity_factory().autoenable_created_entities = false;
    factory->set_qos(disabled);
    p = factory->create_participant(domain, qos, listener, fdds::StatusMask::none());
    factory->set_qos(saved);
  }
  if (p == nullptr) {
    return fail("Fast DDS refused the participant");
  }
  qos.wire_protocol().default_unicast_locator_list.clear();
  qos.wire_protocol().default_unicast_locator_list.push_back(shm_unicast_locator(*p));
  if (p->set_qos(qos) != ReturnCode_t::RETCODE_OK || p->enable() != ReturnCode_t::RETCODE_OK) {
    factory->delete_participant(p);
    return fail("Fast DDS refused the participant with a shared-memory user-data locator");
  }
  return p;
}

}  // namespace mrac::dds
