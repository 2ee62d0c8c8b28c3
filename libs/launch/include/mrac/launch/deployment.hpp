#pragma once
/// The deployment part of a launch file (deploy/launch/multihost*.yaml): which hosts there
/// are, their addresses, which processes each runs, and how participants discover each other.
/// Schema and semantics: docs/deployment.md. Set-up code only.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mrac/common/error.hpp"

namespace mrac::launch {

struct HostSpec {
  std::string name;                    ///< e.g. "io"; `mrac-launch FILE --host io`
  std::string address;                 ///< its IPv4 unicast address, e.g. "10.77.14.1"
  std::vector<std::string> processes;  ///< names from the file's `processes`
  std::string where;                   ///< "<file>: hosts[i]", for messages
};

/// A Fast DDS discovery server (`fastdds discovery`) on one of the hosts.
struct DiscoveryServerSpec {
  std::string host;        ///< a host name of the file
  std::uint16_t port = 0;  ///< its UDP port on that host's address
};

enum class DiscoveryMode { kStaticPeers, kServer };

struct Deployment {
  std::vector<HostSpec> hosts;
  DiscoveryMode discovery = DiscoveryMode::kStaticPeers;
  /// kServer: the primary first, then the backup; every participant is a client of each.
  std::vector<DiscoveryServerSpec> servers;
};

/// A dotted-quad IPv4 unicast address (not 0.0.0.0, multicast, broadcast or 127.x: the
/// other hosts could not reach it).
Result<void> check_unicast_address(std::string_view address);

/// The host of that name, or nullptr.
const HostSpec* find_host(const Deployment& deployment, std::string_view name);

/// The address of the host of that name ("" when unknown).
std::string host_address(const Deployment& deployment, std::string_view name);

/// The GUID prefix `fastdds discovery -i <index>` gives its server (Fast DDS 2.9.1,
/// ServerAttributes.h): "44.53.<index in hex>.5f.45.50.52.4f.53.49.4d.41"; index 0-255.
std::string server_guid_prefix(std::size_t index);

}  // namespace mrac::launch
