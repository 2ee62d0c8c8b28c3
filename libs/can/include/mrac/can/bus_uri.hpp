#pragma once
/// Parsing of bus URIs, the only way a service names its bus:
///   socketcan:<ifname>                            e.g. socketcan:can0
///   caneth:<local_port>@<peer_host>:<peer_port>   e.g. caneth:11898@127.0.0.1:11899
/// `peer_host` is a numeric IPv4 address or `localhost`; nothing else is resolved.
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>

#include "mrac/common/error.hpp"

namespace mrac::can {

/// A SocketCAN network interface.
struct SocketCanUri {
  std::string ifname;
};

/// A CAN-ETH (CAN over UDP) endpoint pair. Addresses are in host byte order.
struct CanEthUri {
  std::uint16_t local_port = 0;
  std::uint32_t peer_ipv4 = 0;
  std::uint16_t peer_port = 0;

  /// True when the peer is in 127.0.0.0/8: the local port is then bound on 127.0.0.1 only.
  bool peer_is_loopback() const noexcept { return (peer_ipv4 >> 24) == 127U; }
};

using BusUri = std::variant<SocketCanUri, CanEthUri>;

/// The accepted forms, for error messages and `--help` texts.
inline constexpr std::string_view kBusUriForms =
    "socketcan:<ifname> or caneth:<local_port>@<peer_host>:<peer_port> "
    "(peer_host: numeric IPv4 or localhost, ports 1-65535)";

/// Parses a bus URI. The error quotes the URI, says what is wrong and lists the accepted forms.
Result<BusUri> parse_bus_uri(std::string_view uri);

}  // namespace mrac::can
