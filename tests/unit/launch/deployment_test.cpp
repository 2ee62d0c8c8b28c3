#include <gtest/gtest.h>

#include <string>

#include "mrac/launch/host_profile.hpp"
#include "mrac/launch/launch_file.hpp"

namespace mrac::launch {
namespace {

const std::string kProcesses =
    "processes:\n"
    "  - {name: gateway, exec: mrac-gateway}\n"
    "  - {name: joint1, exec: mrac-joint}\n"
    "  - {name: joint2, exec: mrac-joint}\n";

const std::string kHosts =
    "hosts:\n"
    "  - {name: io, address: 10.77.14.1, processes: [gateway]}\n"
    "  - {name: joints, address: 10.77.14.2, processes: [joint1, joint2]}\n";

std::string parse_error(const std::string& text) {
  auto file = parse_launch_file(text, "deploy.yaml");
  EXPECT_FALSE(file.has_value());
  return file ? "" : file.error().message;
}

// A minimal stand-in for deploy/dds/loopback.xml: the presets are what gets copied.
const std::string kLoopback =
    "<dds><profiles><participant profile_name=\"mrac_participant\"/>"
    "<data_writer profile_name=\"loop_writer\"><qos/></data_writer>"
    "<data_reader profile_name=\"loop_reader\"><qos/></data_reader></profiles></dds>";

TEST(Deployment, ParsesHostsAddressesAndProcesses) {
  auto file = parse_launch_file(kHosts + kProcesses, "deploy.yaml");
  ASSERT_TRUE(file.has_value()) << file.error().message;
  ASSERT_TRUE(file->deployment.has_value());
  ASSERT_EQ(file->deployment->hosts.size(), 2U);
  EXPECT_EQ(file->deployment->hosts[1].name, "joints");
  EXPECT_EQ(file->deployment->hosts[1].address, "10.77.14.2");
  EXPECT_EQ(file->deployment->hosts[1].processes, (std::vector<std::string>{"joint1", "joint2"}));
  EXPECT_EQ(file->deployment->discovery, DiscoveryMode::kStaticPeers);
}

TEST(Deployment, AFileWithoutHostsHasNoDeployment) {
  auto file = parse_launch_file(kProcesses, "sim.yaml");
  ASSERT_TRUE(file.has_value());
  EXPECT_FALSE(file->deployment.has_value());
}

TEST(Deployment, BadFilesNameTheProblem) {
  EXPECT_NE(parse_error("hosts:\n  - {name: io, address: 10.77.14.1, processes: [gateway, "
                        "joint1, joint2, jointX]}\n" +
                        kProcesses)
                .find("'jointX' is not a process of the file"),
            std::string::npos);
  EXPECT_NE(parse_error("hosts:\n  - {name: io, address: 10.77.14.1, processes: [gateway]}\n" +
                        kProcesses)
                .find("no host runs process 'joint1'"),
            std::string::npos);
  EXPECT_NE(parse_error("hosts:\n  - {name: a, address: 10.77.14.1, processes: [gateway, joint1]}"
                        "\n  - {name: b, address: 10.77.14.2, processes: [joint1, joint2]}\n" +
                        kProcesses)
                .find("'joint1' already runs on host 'a'"),
            std::string::npos);
  EXPECT_NE(parse_error("hosts:\n  - {name: a, address: 10.77.14.1, processes: [gateway]}\n"
                        "  - {name: a, address: 10.77.14.2, processes: [joint1, joint2]}\n" +
                        kProcesses)
                .find("'a' is already used by another host"),
            std::string::npos);
  EXPECT_NE(parse_error("hosts:\n  - {name: a, address: 10.77.14.1, processes: [gateway]}\n"
                        "  - {name: b, address: 10.77.14.1, processes: [joint1, joint2]}\n" +
                        kProcesses)
                .find("'10.77.14.1' is already used by another host"),
            std::string::npos);
  EXPECT_NE(parse_error("hosts:\n  - {name: a, address: 10.77.14, processes: [gateway, joint1, "
                        "joint2]}\n" +
                        kProcesses)
                .find("'10.77.14' is not a dotted-quad IPv4 address"),
            std::string::npos);
  EXPECT_NE(parse_error("hosts:\n  - {name: a, address: 127.0.0.1, processes: [gateway, joint1, "
                        "joint2]}\n" +
                        kProcesses)
                .find("not a unicast address another host can reach"),
            std::string::npos);
  EXPECT_NE(parse_error("hosts:\n  - {name: a, address: 239.255.0.1, processes: [gateway, "
                        "joint1, joint2]}\n" +
                        kProcesses)
                .find("not a unicast address another host can reach"),
            std::string::npos);
  EXPECT_NE(parse_error(kHosts +
                        "discovery: {mode: server, servers: [{host: nowhere, port: "
                        "11811}]}\n" +
                        kProcesses)
                .find("'nowhere' is not a host of the file"),
            std::string::npos);
  EXPECT_NE(parse_error(kHosts + "discovery: {mode: gossip}\n" + kProcesses).find("gossip"),
            std::string::npos);
}

TEST(HostProfile, StaticPeersAreEveryHostUnicastOnlyWithTheLoopbackPresets) {
  auto file = parse_launch_file(kHosts + kProcesses, "deploy.yaml");
  ASSERT_TRUE(file.has_value());
  const auto& d = *file->deployment;
  auto xml = host_profile_xml(d, d.hosts[1], "joint1", kLoopback);
  ASSERT_TRUE(xml.has_value()) << xml.error().message;
  EXPECT_NE(xml->find("<useBuiltinTransports>false</useBuiltinTransports>"), std::string::npos);
  EXPECT_NE(xml->find("<interfaceWhiteList><address>10.77.14.2</address>"), std::string::npos);
  EXPECT_NE(xml->find("<metatrafficUnicastLocatorList><locator><udpv4><address>10.77.14.2<"),
            std::string::npos);
  const auto peers = xml->find("<initialPeersList>");
  ASSERT_NE(peers, std::string::npos);
  EXPECT_NE(xml->find("<address>10.77.14.1</address>", peers), std::string::npos);
  EXPECT_NE(xml->find("<address>10.77.14.2</address>", peers), std::string::npos);
  EXPECT_NE(xml->find("<avoid_builtin_multicast>true</avoid_builtin_multicast>"),
            std::string::npos);
  EXPECT_EQ(xml->find("ulticastLocatorList"), std::string::npos) << "no multicast locator";
  EXPECT_EQ(xml->find("239."), std::string::npos);
  EXPECT_NE(xml->find("<data_reader profile_name=\"loop_reader\">"), std::string::npos);
  EXPECT_NE(xml->find("<defaultUnicastLocatorList><locator><udpv4><address>10.77.14.2<"),
            std::string::npos)
      << "samples over one transport: UDPv4 on the host's address";
  EXPECT_EQ(xml->find("<type>SHM</type>"), std::string::npos);
}

TEST(HostProfile, DiscoveryServersMakeEveryParticipantAClientOfBoth) {
  auto file = parse_launch_file(kHosts +
                                    "discovery:\n  mode: server\n  servers:\n"
                                    "    - {host: io, port: 11811}\n"
                                    "    - {host: joints, port: 11812}\n" +
                                    kProcesses,
                                "deploy.yaml");
  ASSERT_TRUE(file.has_value()) << file.error().message;
  const auto& d = *file->deployment;
  auto xml = host_profile_xml(d, d.hosts[0], "gateway", kLoopback);
  ASSERT_TRUE(xml.has_value());
  EXPECT_NE(xml->find("<discoveryProtocol>CLIENT</discoveryProtocol>"), std::string::npos);
  EXPECT_NE(xml->find("prefix=\"44.53.00.5f.45.50.52.4f.53.49.4d.41\""), std::string::npos);
  EXPECT_NE(xml->find("prefix=\"44.53.01.5f.45.50.52.4f.53.49.4d.41\""), std::string::npos);
  EXPECT_NE(xml->find("<address>10.77.14.2</address><port>11812</port>"), std::string::npos);
  EXPECT_EQ(xml->find("<initialPeersList>"), std::string::npos);
  auto backup = server_profile_xml(d, 1);
  ASSERT_TRUE(backup.has_value());
  EXPECT_NE(backup->find("<discoveryProtocol>BACKUP</discoveryProtocol>"), std::string::npos);
  EXPECT_NE(backup->find("<prefix>44.53.01.5f.45.50.52.4f.53.49.4d.41</prefix>"),
            std::string::npos);
  EXPECT_NE(backup->find("<address>10.77.14.1</address><port>11811</port>"), std::string::npos)
      << "the backup links to the primary";
}

TEST(HostProfile, ALoopbackProfileWithoutPresetsIsAnError) {
  auto file = parse_launch_file(kHosts + kProcesses, "deploy.yaml");
  ASSERT_TRUE(file.has_value());
  auto xml = host_profile_xml(*file->deployment, file->deployment->hosts[0], "gateway", "<dds/>");
  ASSERT_FALSE(xml.has_value());
  EXPECT_NE(xml.error().message.find("no data_writer/data_reader presets"), std::string::npos);
}

}  // namespace
}  // namespace mrac::launch
