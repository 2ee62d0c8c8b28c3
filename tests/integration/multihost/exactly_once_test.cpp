// Samples cross one transport only with the generated multi-host profiles: a writer's
// same-host reader and its cross-host reader each get every sample once, over UDP. And why not
// SHM for the same-host one: with SHM + UDP user-data locators, Fast DDS 2.9.1 sends each
// sample to both (docs/performance.md), which the second case shows on the wire. Three
// dds_peer processes on two namespace hosts, tshark in the writer's.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "capture.hpp"
#include "lab_test.hpp"
#include "mrac/launch/host_profile.hpp"
#include "mrac/launch/launch_file.hpp"
#include "process.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;
using MultihostTransport = LabTest;

constexpr const char* kDeployment =
    "hosts:\n"
    "  - {name: a, address: 10.77.14.1, processes: [pub, sub_local]}\n"
    "  - {name: b, address: 10.77.14.2, processes: [sub_remote]}\n"
    "processes:\n"
    "  - {name: pub, exec: dds_peer}\n"
    "  - {name: sub_local, exec: dds_peer}\n"
    "  - {name: sub_remote, exec: dds_peer}\n";

// The generated profile of `process`, written to `dir`; with `shm_too`, edited to announce a
// shared-memory user-data locator as well as the UDP one (Fast DDS's default locators).
std::string write_profile(const launch::LaunchFile& file, const std::string& process,
                          const std::string& dir, bool shm_too) {
  const auto& d = *file.deployment;
  const launch::HostSpec* host = nullptr;
  for (const auto& h : d.hosts) {
    for (const auto& p : h.processes) {
      host = p == process ? &h : host;
    }
  }
  auto xml = launch::host_profile_xml(
      d, *host, process, read_file(std::string(MRAC_SOURCE_DIR) + "/deploy/dds/loopback.xml"));
  EXPECT_TRUE(xml.has_value());
  std::string text = xml.value_or("");
  if (shm_too) {
    const auto begin = text.find("<defaultUnicastLocatorList>");
    const auto end = text.find("</defaultUnicastLocatorList>");
    EXPECT_NE(end, std::string::npos);
    text.erase(begin, end + std::string("</defaultUnicastLocatorList>").size() - begin);
    const std::string descriptors = "<transport_descriptors>";
    text.insert(text.find(descriptors) + descriptors.size(),
                "<transport_descriptor><transport_id>shm</transport_id><type>SHM</type>"
                "<rtps_dump_file>" +
                    dir + "/" + process +
                    "_shm_dump.txt</rtps_dump_file>"
                    "</transport_descriptor>");
    const std::string transports = "<userTransports>";
    text.insert(text.find(transports) + transports.size(), "<transport_id>shm</transport_id>");
  }
  const std::string path = dir + "/" + process + ".xml";
  std::ofstream(path) << text;
  return path;
}

struct Wire {
  std::string dir;
  std::size_t discovery = 0;
  std::map<std::string, std::size_t> samples_to;  // user-writer DATA submessages by destination
};

// 200 samples from host a's writer to its readers on a and b, captured in a; both readers
// must get all 200 once, in order.
Wire pub_sub(const NetnsLab* lab, const std::string& name, bool shm_too) {
  Wire wire;
  const std::string dir = scratch_dir(name);
  wire.dir = dir;
  auto file = launch::parse_launch_file(kDeployment, "exactly_once.yaml");
  EXPECT_TRUE(file.has_value()) << (file ? "" : file.error().message);
  if (!file) {
    return wire;
  }
  const unsigned domain = test_domain_id(shm_too ? 8 : 7);
  const std::string count = "200";
  const unsigned first_port = 7400 + 250 * domain;

  const std::string pcap = dir + "/a.pcap";
  auto capture =
      ChildProcess::start(lab->in_host(1, {"/usr/bin/tshark", "-i", "any", "-q", "-w", pcap, "-f",
                                           "udp portrange " + std::to_string(first_port) + "-" +
                                               std::to_string(first_port + 249)}),
                          dir + "/tshark.log");
  for (int i = 0;
       i < 100 && read_file(dir + "/tshark.log").find("Capturing on") == std::string::npos; ++i) {
    std::this_thread::sleep_for(50ms);
  }
  std::this_thread::sleep_for(1s);  // dumpcap starts after tshark prints "Capturing on"

  auto peer = [&](int host, const std::string& process, const std::string& role) {
    return ChildProcess::start(
        lab->in_host(host, {bin_path("dds_peer"), "--role", role, "--count", count, "--rate-hz",
                            "100", "--deadline-ms", "1000", "--timeout-s", shm_too ? "12" : "40",
                            "--domain", std::to_string(domain), "--dds-profile",
                            write_profile(*file, process, dir, shm_too)}),
        dir + "/" + process + ".log");
  };
  auto local = peer(1, "sub_local", "sub");
  auto remote = peer(2, "sub_remote", "sub");
  std::this_thread::sleep_for(2s);  // both readers discovered before the first sample
  auto pub = peer(1, "pub", "pub");
  const auto pub_code = pub.wait_for(60s);
  const auto local_code = local.wait_for(45s);
  const auto remote_code = remote.wait_for(45s);
  std::this_thread::sleep_for(500ms);
  capture.signal(SIGINT);
  capture.wait_for(10s);
  capture.stop();

  EXPECT_EQ(pub_code.value_or(-1), 0) << read_file(dir + "/pub.log");
  for (const char* sub : {"sub_local", "sub_remote"}) {
    if (shm_too) {
      break;  // this case counts what went on the wires, not what the readers kept
    }
    const std::string log = read_file(dir + "/" + sub + ".log");
    EXPECT_NE(log.find("received 200 of 200, out_of_order 0"), std::string::npos)
        << sub << ": every sample once, in order (a second copy counts as out of order):\n"
        << log;
  }
  if (!shm_too) {
    EXPECT_EQ(local_code.value_or(-1), 0);
    EXPECT_EQ(remote_code.value_or(-1), 0);
  }

  const auto fields =
      run(lab->in_host(1, {"/usr/bin/tshark", "-r", pcap, "-Y", "rtps.sm.id == 0x15", "-T",
                           "fields", "-e", "ip.dst", "-e", "rtps.sm.wrEntityId"}),
          60s, dir + "/fields.txt");
  EXPECT_EQ(fields.exit_code, 0) << fields.output.substr(0, 2000);
  std::istringstream lines(fields.output);
  for (std::string line; std::getline(lines, line);) {
    const std::string dst = line.substr(0, line.find('\t'));
    for (std::size_t at = line.find("0x"); at != std::string::npos; at = line.find("0x", at + 2)) {
      const std::string kind = line.substr(at + 8, 2);
      if (kind == "c2" || kind == "c3") {
        ++wire.discovery;
      } else {
        ++wire.samples_to[dst];
      }
    }
  }
  std::printf(
      "%s: UDP DATA from host a: %zu discovery; samples to 10.77.14.1 (same host): %zu, "
      "to 10.77.14.2: %zu\n",
      name.c_str(), wire.discovery, wire.samples_to["10.77.14.1"], wire.samples_to["10.77.14.2"]);
  EXPECT_GT(wire.discovery, 0U) << "the capture saw discovery, so it worked";
  return wire;
}

#define MRAC_LAB_OR_SKIP(var, hosts)                                                          \
  if (!tshark_installed()) {                                                                  \
    GTEST_SKIP() << "tshark is not installed (deploy/test.sh installs it): no capture check"; \
  }                                                                                           \
  std::string why;                                                                            \
  auto var = NetnsLab::create(hosts, why);                                                    \
  if (!(var)) {                                                                               \
    GTEST_SKIP() << why;                                                                      \
  }

TEST_F(MultihostTransport, SameHostAndCrossHostReadersEachGetEverySampleExactlyOnce) {
  MRAC_LAB_OR_SKIP(lab, 2);
  auto wire = pub_sub(&*lab, "multihost_exactly_once", false);
  EXPECT_EQ(wire.samples_to["10.77.14.1"], 200U) << "the same-host reader: each sample once";
  EXPECT_EQ(wire.samples_to["10.77.14.2"], 200U) << "the cross-host reader: each sample once";
}

// Why the profile has no SHM user-data locator: with both, the same-host reader is sent every
// sample over UDP as well as over SHM (it drops the second copy). Fails when a Fast DDS update
// stops sending the UDP copy; then SHM between the processes of one host becomes possible.
TEST_F(MultihostTransport, WithShmAndUdpLocatorsFastDdsSendsSameHostSamplesOverBoth) {
  MRAC_LAB_OR_SKIP(lab, 2);
  auto wire = pub_sub(&*lab, "multihost_shm_and_udp", true);
  // Best effort: the samples written before a reader matched are lost (measured: 8 of 200).
  const std::size_t over_shm =
      occurrences(read_file(wire.dir + "/pub_shm_dump.txt"), "52 54 50 53");  // RTPS messages
  std::printf("with SHM + UDP: %zu samples over SHM, %zu over UDP to the same-host reader\n",
              over_shm, wire.samples_to["10.77.14.1"]);
  EXPECT_GE(wire.samples_to["10.77.14.1"], 150U) << "the UDP copies to the same-host reader";
  EXPECT_EQ(over_shm, wire.samples_to["10.77.14.1"]) << "each of them also over SHM";
  EXPECT_EQ(wire.samples_to["10.77.14.2"], 200U) << "the cross-host reader: UDP only";
}

}  // namespace
}  // namespace mrac::test
