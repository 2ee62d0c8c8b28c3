#include "mrac/can/bus_uri.hpp"

#include <gtest/gtest.h>

#include <string>

#include "mrac/can/can_bus.hpp"

namespace mrac::can {
namespace {

std::string error_of(std::string_view uri) {
  auto parsed = parse_bus_uri(uri);
  EXPECT_FALSE(parsed.has_value()) << uri << " was accepted";
  return parsed ? std::string() : parsed.error().message;
}

TEST(BusUri, ParsesSocketCan) {
  auto parsed = parse_bus_uri("socketcan:can0");

  ASSERT_TRUE(parsed.has_value()) << parsed.error().message;
  ASSERT_TRUE(std::holds_alternative<SocketCanUri>(*parsed));
  EXPECT_EQ(std::get<SocketCanUri>(*parsed).ifname, "can0");
}

TEST(BusUri, ParsesCanEthWithNumericPeer) {
  auto parsed = parse_bus_uri("caneth:11898@192.168.1.20:11899");

  ASSERT_TRUE(parsed.has_value()) << parsed.error().message;
  const auto& caneth = std::get<CanEthUri>(*parsed);
  EXPECT_EQ(caneth.local_port, 11898);
  EXPECT_EQ(caneth.peer_ipv4, 0xC0A80114U);
  EXPECT_EQ(caneth.peer_port, 11899);
  EXPECT_FALSE(caneth.peer_is_loopback());
}

TEST(BusUri, LocalhostIsLoopback) {
  auto parsed = parse_bus_uri("caneth:1@localhost:65535");

  ASSERT_TRUE(parsed.has_value()) << parsed.error().message;
  const auto& caneth = std::get<CanEthUri>(*parsed);
  EXPECT_EQ(caneth.peer_ipv4, 0x7F000001U);
  EXPECT_EQ(caneth.peer_port, 65535);
  EXPECT_TRUE(caneth.peer_is_loopback());
}

TEST(BusUri, ErrorsQuoteTheUriAndListTheAcceptedForms) {
  const std::string message = error_of("can0");

  EXPECT_NE(message.find("'can0'"), std::string::npos) << message;
  EXPECT_NE(message.find("unknown scheme"), std::string::npos) << message;
  EXPECT_NE(message.find("socketcan:<ifname>"), std::string::npos) << message;
  EXPECT_NE(message.find("caneth:<local_port>@<peer_host>:<peer_port>"), std::string::npos)
      << message;
}

TEST(BusUri, EachBadPartIsNamed) {
  struct Case {
    const char* uri;
    const char* says;
  };
  const Case cases[] = {
      {"", "unknown scheme"},
      {"SocketCAN:can0", "unknown scheme"},
      {"udp:11898@127.0.0.1:11899", "unknown scheme"},
      {"socketcan:", "interface name is missing"},
      {"socketcan:averyveryverylongname", "longer than 15"},
      {"socketcan:can/0", "not a valid interface name"},
      {"socketcan:..", "not a valid interface name"},
      {"caneth:11898", "'@'"},
      {"caneth:11898@127.0.0.1", "':'"},
      {"caneth:@127.0.0.1:11899", "local port ''"},
      {"caneth:0@127.0.0.1:11899", "local port '0'"},
      {"caneth:65536@127.0.0.1:11899", "local port '65536'"},
      {"caneth:-1@127.0.0.1:11899", "local port '-1'"},
      {"caneth:+5@127.0.0.1:11899", "local port '+5'"},
      {"caneth:11898@127.0.0.1:x", "peer port 'x'"},
      {"caneth:11898@127.0.0.1:", "peer port ''"},
      {"caneth:11898@127.0.0.1:11899 ", "peer port '11899 '"},
      {"caneth:11898@example.com:11899", "no name is resolved"},
      {"caneth:11898@:11899", "peer host ''"},
      {"caneth:11898@127.1:11899", "peer host '127.1'"},
      {"caneth:11898@256.0.0.1:11899", "peer host '256.0.0.1'"},
      {"caneth:11898@::1:11899", "peer host '::1'"},
      {"caneth:11898@0.0.0.0:11899", "not a unicast address"},
      {"caneth:11898@239.1.2.3:11899", "not a unicast address"},
      {"caneth:11898@127.0.0.1:11898", "talk to itself"},
  };
  for (const Case& c : cases) {
    const std::string message = error_of(c.uri);

    EXPECT_NE(message.find(c.says), std::string::npos) << c.uri << " -> " << message;
    EXPECT_NE(message.find("bus URI '" + std::string(c.uri) + "'"), std::string::npos) << message;
  }
}

TEST(BusUri, OpenBusReportsTheParseError) {
  auto bus = open_bus("caneth:11898@nowhere:11899");

  ASSERT_FALSE(bus.has_value());
  EXPECT_NE(bus.error().message.find("'nowhere'"), std::string::npos) << bus.error().message;
}

}  // namespace
}  // namespace mrac::can
