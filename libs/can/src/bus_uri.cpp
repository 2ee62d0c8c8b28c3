#include "mrac/can/bus_uri.hpp"

#include <arpa/inet.h>

#include <charconv>
#include <string>

#include "text.hpp"

namespace mrac::can {
namespace {

constexpr std::string_view kSocketCanScheme = "socketcan:";
constexpr std::string_view kCanEthScheme = "caneth:";
constexpr std::size_t kMaxIfnameLength = 15;  // IFNAMSIZ - 1
constexpr std::uint32_t kLoopbackIpv4 = 0x7F000001;

std::unexpected<Error> uri_error(std::string_view uri, std::string_view problem) {
  return fail(detail::cat({"bus URI '", uri, "': ", problem, "; accepted forms: ", kBusUriForms}));
}

Result<std::uint16_t> parse_port(std::string_view uri, std::string_view text,
                                 std::string_view what) {
  unsigned value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || text.size() > 5 || ec != std::errc{} || ptr != end || value == 0 ||
      value > 65535) {
    return uri_error(uri, detail::cat({what, " '", text, "' is not a port number in 1-65535"}));
  }
  return static_cast<std::uint16_t>(value);
}

Result<std::uint32_t> parse_host(std::string_view uri, std::string_view host) {
  if (host == "localhost") {
    return kLoopbackIpv4;
  }
  in_addr address{};
  const std::string text(host);
  if (host.empty() || inet_pton(AF_INET, text.c_str(), &address) != 1) {
    return uri_error(uri, detail::cat({"peer host '", host,
                                       "' is not a numeric IPv4 address or localhost (no name "
                                       "is resolved)"}));
  }
  const std::uint32_t ipv4 = ntohl(address.s_addr);
  if (ipv4 == 0 || ipv4 == 0xFFFFFFFF || (ipv4 >> 28) == 0xE) {
    return uri_error(uri, detail::cat({"peer host '", host, "' is not a unicast address"}));
  }
  return ipv4;
}

Result<BusUri> parse_socketcan(std::string_view uri, std::string_view ifname) {
  if (ifname.empty()) {
    return uri_error(uri, "the interface name is missing");
  }
  if (ifname.size() > kMaxIfnameLength) {
    return uri_error(uri, detail::cat({"interface name '", ifname, "' is longer than ",
                                       std::to_string(kMaxIfnameLength), " characters"}));
  }
  const bool bad_character = ifname.find_first_of("/: \t\r\n") != std::string_view::npos;
  if (bad_character || ifname == "." || ifname == "..") {
    return uri_error(uri, detail::cat({"'", ifname, "' is not a valid interface name"}));
  }
  return SocketCanUri{std::string(ifname)};
}

Result<BusUri> parse_caneth(std::string_view uri, std::string_view rest) {
  const std::size_t at = rest.find('@');
  if (at == std::string_view::npos) {
    return uri_error(uri, "'@' between the local port and the peer is missing");
  }
  const std::string_view peer = rest.substr(at + 1);
  const std::size_t colon = peer.rfind(':');
  if (colon == std::string_view::npos) {
    return uri_error(uri, "':' between the peer host and the peer port is missing");
  }
  auto local_port = parse_port(uri, rest.substr(0, at), "local port");
  if (!local_port) {
    return std::unexpected(local_port.error());
  }
  auto peer_ipv4 = parse_host(uri, peer.substr(0, colon));
  if (!peer_ipv4) {
    return std::unexpected(peer_ipv4.error());
  }
  auto peer_port = parse_port(uri, peer.substr(colon + 1), "peer port");
  if (!peer_port) {
    return std::unexpected(peer_port.error());
  }
  if (*peer_ipv4 == kLoopbackIpv4 && *local_port == *peer_port) {
    return uri_error(uri,
                     "the local and the peer endpoint are the same (the bus would talk "
                     "to itself)");
  }
  return CanEthUri{.local_port = *local_port, .peer_ipv4 = *peer_ipv4, .peer_port = *peer_port};
}

}  // namespace

Result<BusUri> parse_bus_uri(std::string_view uri) {
  if (uri.starts_with(kSocketCanScheme)) {
    return parse_socketcan(uri, uri.substr(kSocketCanScheme.size()));
  }
  if (uri.starts_with(kCanEthScheme)) {
    return parse_caneth(uri, uri.substr(kCanEthScheme.size()));
  }
  return uri_error(uri, "unknown scheme");
}

}  // namespace mrac::can
