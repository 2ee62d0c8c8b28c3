#pragma once
/// Which transport carries user data (samples) between participants on this host.
///
/// Fast DDS 2.9.1 gives a participant one default unicast locator per transport and its
/// writers send every sample to all of a reader's locators: with the profile's SHM plus UDPv4,
/// each same-host reader got every sample twice, once per transport (seen with
/// SharedMemTransportDescriptor::rtps_dump_file and a loopback capture; docs/performance.md).
/// The profile's participant property `mrac.user_data_transport` chooses:
///   - "shm": one shared-memory locator for user data (no XML syntax exists for it).
///     Discovery keeps the profile's UDPv4 metatraffic locators and initial peers; a
///     participant on another host cannot reach this one's samples.
///   - "all" or absent: the profile's defaultUnicastLocatorList, or Fast DDS's default, one
///     locator per transport. The allocation tests use "all" on the profile less its SHM
///     transport (Fast DDS's SHM send allocates; tests/integration/perf/udp_profile.hpp).
#include <string>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include "mrac/common/error.hpp"

namespace mrac::dds {

inline constexpr const char* kUserDataTransportProperty = "mrac.user_data_transport";

enum class UserDataTransport { kAll, kShm };

/// The profile's choice, checked: a bad value, "shm" without a SHM transport, or "shm" with
/// the profile's own default unicast locators are errors naming the profile and the problem.
Result<UserDataTransport> user_data_transport(
    const eprosima::fastdds::dds::DomainParticipantQos& qos, const std::string& profile_file);

/// Partitions of a reader / writer in `partition` ("" = the default one), as announced.
/// Under kShm our readers announce shared-memory locators only, which no participant but a
/// Fast DDS one on this host can use: a foreign writer (Cyclone DDS, or a Fast DDS peer with
/// user data on UDP) would match them, look healthy and lose every sample (docs/topics.md). So under
/// kShm a reader is only in the namespace kShmPartition ("mrac.shm", "mrac.shm.joint2") and no
/// foreign writer matches it; a writer is in the plain partitions as well, so foreign readers
/// still get our samples (our writers reach their UDP locators). Under kAll: unchanged.
std::vector<std::string> reader_partitions(UserDataTransport transport,
                                           const std::string& partition);
std::vector<std::string> writer_partitions(UserDataTransport transport,
                                           const std::string& partition);

inline constexpr const char* kShmPartition = "mrac.shm";

/// A participant created with `qos`, announcing user-data locators as `transport` says.
/// For kShm it is created disabled, given one SHM locator of this host (port chosen by
/// Fast DDS) and then enabled.
Result<eprosima::fastdds::dds::DomainParticipant*> create_participant(
    eprosima::fastdds::dds::DomainId_t domain, eprosima::fastdds::dds::DomainParticipantQos qos,
    UserDataTransport transport, eprosima::fastdds::dds::DomainParticipantListener* listener);

}  // namespace mrac::dds
