// Two processes exchange JointState through the loopback profile (docs/topics.md).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "capture.hpp"
#include "process.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;

const std::string kPeer = std::string(MRAC_BIN_DIR) + "/dds_peer";

struct PeerRun {
  std::optional<int> sub_code;
  std::optional<int> pub_code;
  std::string sub_log;
};

PeerRun pub_sub(const std::string& dir, const std::string& domain, const std::string& count,
                const std::string& profile = {}) {
  std::vector<std::string> sub_args{kPeer, "--role", "sub", "--count", count, "--deadline-ms",
                                    "30", "--timeout-s", "40", "--domain", domain};
  std::vector<std::string> pub_args{kPeer, "--role", "pub", "--count", count, "--rate-hz", "100",
                                    "--deadline-ms", "30", "--domain", domain};
  if (!profile.empty()) {
    for (auto* args : {&sub_args, &pub_args}) {
      args->insert(args->end(), {"--dds-profile", profile});
    }
  }
  auto sub = ChildProcess::start(sub_args, dir + "/sub.log");
  auto pub = ChildProcess::start(pub_args, dir + "/pub.log");
  PeerRun r;
  r.sub_code = sub.wait_for(60s);
  r.pub_code = pub.wait_for(10s);
  r.sub_log = read_file(dir + "/sub.log");
  return r;
}

TEST(DdsTwoProcess, FiveHundredSamplesAt100HzInOrderWithoutDeadlineMiss) {
  const std::string dir = scratch_dir("dds_two_process");
  const PeerRun r = pub_sub(dir, std::to_string(test_domain_id(1)), "500");
  ASSERT_TRUE(r.sub_code.has_value()) << "subscriber did not finish: " << r.sub_log;
  EXPECT_EQ(*r.sub_code, 0) << r.sub_log;
  EXPECT_NE(r.sub_log.find("received 500 of 500, out_of_order 0"), std::string::npos) << r.sub_log;
  ASSERT_TRUE(r.pub_code.has_value());
  EXPECT_EQ(*r.pub_code, 0) << read_file(dir + "/pub.log");
}

// The loopback profile with each `from` replaced by its `to`, written to `dir`.
std::string edited_profile(const std::string& dir,
                           const std::vector<std::pair<std::string, std::string>>& edits) {
  std::string xml = read_file(std::string(MRAC_SOURCE_DIR) + "/deploy/dds/loopback.xml");
  for (const auto& [from, to] : edits) {
    const auto at = xml.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) {
      xml.replace(at, from.size(), to);
    }
  }
  const std::string path = dir + "/profile.xml";
  std::ofstream(path) << xml;
  return path;
}

// The profile's shm option, and the one-UDPv4-locator alternative to it.
const std::string kShmProperty =
    "<propertiesPolicy>\n"
    "          <properties>\n"
    "            <property>\n"
    "              <name>mrac.user_data_transport</name>\n"
    "              <value>shm</value>\n"
    "            </property>\n"
    "          </properties>\n"
    "        </propertiesPolicy>";
const std::string kUdpUserLocator =
    "<defaultUnicastLocatorList><locator><udpv4><address>127.0.0.1</address></udpv4></locator>"
    "</defaultUnicastLocatorList>";

struct WireCount {
  std::size_t discovery = 0;  ///< DATA submessages of builtin writers (entity ids ...c2/c3)
  std::size_t samples = 0;    ///< of user writers (...02/03): JointState
};

// 200 JointState samples between two dds_peer processes (`profile` empty: the project's), with
// every UDP datagram of the domain's RTPS ports captured: DATA submessages on UDP, by writer.
WireCount samples_on_udp(const std::string& dir, unsigned domain, const std::string& profile) {
  WireCount count;
  // Every RTPS port of the domain: 7400 + 250 * domain + [0, 250).
  const unsigned first_port = 7400 + 250 * domain;
  const auto probe_port = static_cast<std::uint16_t>(first_port + 249);
  std::string error;
  auto capture = LoopbackCapture::start(dir,
                                        "udp portrange " + std::to_string(first_port) + "-" +
                                            std::to_string(first_port + 249),
                                        probe_port, error);
  EXPECT_TRUE(capture.has_value()) << error;
  if (!capture) {
    return count;
  }
  const PeerRun r = pub_sub(dir, std::to_string(domain), "200", profile);
  capture->stop();
  EXPECT_TRUE(r.sub_code.has_value() && *r.sub_code == 0) << r.sub_log;
  EXPECT_NE(r.sub_log.find("received 200 of 200, out_of_order 0"), std::string::npos) << r.sub_log;
  const RunResult ids = capture->read(
      {"-Y", "rtps.sm.id == 0x15 || rtps.sm.id == 0x16", "-T", "fields", "-e",
       "rtps.sm.wrEntityId"},
      "writer_ids.txt");
  EXPECT_EQ(ids.exit_code, 0) << ids.output.substr(0, 2000);
  std::istringstream lines(ids.output);
  for (std::string line; std::getline(lines, line);) {
    for (std::size_t at = line.find("0x"); at != std::string::npos; at = line.find("0x", at + 2)) {
      const std::string kind = line.substr(at + 8, 2);
      (kind == "c2" || kind == "c3" ? count.discovery : count.samples) += 1;
    }
  }
  std::printf("UDP DATA submessages in the domain's ports: %zu discovery, %zu samples\n",
              count.discovery, count.samples);
  EXPECT_GT(count.discovery, 0U) << "the capture saw discovery, so it worked";
  return count;
}

// The profile's mrac.user_data_transport = shm: samples between processes on this host go over
// shared memory only. Before, Fast DDS 2.9.1 sent every sample over UDP as well.
TEST(DdsTwoProcess, SamplesGoOverSharedMemoryAndOnlyDiscoveryOverUdp) {
  if (!tshark_installed()) {
    GTEST_SKIP() << "tshark is not installed (deploy/test.sh installs it): no capture check";
  }
  const std::string dir = scratch_dir("dds_shm_samples");
  EXPECT_EQ(samples_on_udp(dir, test_domain_id(3), "").samples, 0U);
}

// The alternative the allocation tests use: the property replaced by one UDPv4 locator in
// defaultUnicastLocatorList. Each sample crosses UDP once and the SHM transport carries none.
TEST(DdsTwoProcess, AUdpLocatorListSendsEverySampleOverUdpOnlyOnce) {
  if (!tshark_installed()) {
    GTEST_SKIP() << "tshark is not installed (deploy/test.sh installs it): no capture check";
  }
  const std::string dir = scratch_dir("dds_udp_samples");
  const std::string shm_log = dir + "/shm_dump.txt";
  std::filesystem::remove(shm_log);
  const std::string queue = "<port_queue_capacity>4096</port_queue_capacity>";
  const std::string profile = edited_profile(
      dir, {{kShmProperty, kUdpUserLocator},
            {queue, queue + "<rtps_dump_file>" + shm_log + "</rtps_dump_file>"}});
  EXPECT_EQ(samples_on_udp(dir, test_domain_id(5), profile).samples, 200U);
  EXPECT_EQ(read_file(shm_log).find("52 54 50 53"), std::string::npos)
      << "an RTPS message went over shared memory: " << read_file(shm_log).substr(0, 2000);
}

// A writer whose samples cannot reach a reader must not match it. A writer on
// deploy/dds/interop.xml (samples over UDP only) cannot reach a reader on the default profile
// (SHM locators only), so they never match: the reader is in the "mrac.shm" partitions
// (libs/dds/src/user_data_locator.hpp). The other way round they match and every sample
// arrives, over UDP to the interop reader.
TEST(DdsTwoProcess, AUdpOnlyWriterNeverMatchesAShmOnlyReaderTheOtherWayRoundDelivers) {
  const std::string dir = scratch_dir("dds_mixed_profiles");
  const std::string loopback = std::string(MRAC_SOURCE_DIR) + "/deploy/dds/loopback.xml";
  const std::string interop = std::string(MRAC_SOURCE_DIR) + "/deploy/dds/interop.xml";
  const auto exchange = [&](const std::string& sub_profile, const std::string& pub_profile,
                            const std::string& name, unsigned salt) {
    const std::string domain = std::to_string(test_domain_id(salt));
    auto sub = ChildProcess::start({kPeer, "--role", "sub", "--count", "50", "--timeout-s", "23",
                                    "--domain", domain, "--dds-profile", sub_profile},
                                   dir + "/" + name + "_sub.log");
    auto pub = ChildProcess::start({kPeer, "--role", "pub", "--count", "50", "--rate-hz", "100",
                                    "--domain", domain, "--dds-profile", pub_profile},
                                   dir + "/" + name + "_pub.log");
    const auto pub_code = pub.wait_for(40s);
    const auto sub_code = sub.wait_for(40s);
    EXPECT_TRUE(pub_code.has_value() && sub_code.has_value());
    return std::pair{read_file(dir + "/" + name + "_sub.log"),
                     read_file(dir + "/" + name + "_pub.log")};
  };
  const auto [lost_sub, lost_pub] = exchange(loopback, interop, "udp_to_shm", 7);
  EXPECT_NE(lost_pub.find("no subscriber matched within 20 s"), std::string::npos) << lost_pub;
  EXPECT_NE(lost_sub.find("received 0 of 50"), std::string::npos) << lost_sub;
  const auto [got_sub, got_pub] = exchange(interop, loopback, "shm_to_udp", 8);
  EXPECT_NE(got_sub.find("received 50 of 50, out_of_order 0"), std::string::npos) << got_sub;
}

TEST(DdsTwoProcess, MissingProfileIsAClearErrorAndNonZeroExit) {
  const std::string dir = scratch_dir("dds_missing_profile");
  const auto result = run({kPeer, "--role", "sub", "--dds-profile", "/nonexistent/profile.xml",
                           "--domain", std::to_string(test_domain_id(2))},
                          20s, dir + "/peer.log");
  EXPECT_NE(result.exit_code, 0);
  EXPECT_NE(result.output.find("DDS profile '/nonexistent/profile.xml' is missing or unreadable"),
            std::string::npos)
      << result.output;
}

std::string peer_with_profile(const std::string& dir, const std::string& profile) {
  const auto result = run({kPeer, "--role", "sub", "--dds-profile", profile, "--domain",
                           std::to_string(test_domain_id(4))},
                          20s, dir + "/peer.log");
  EXPECT_NE(result.exit_code, 0) << result.output;
  return result.output;
}

TEST(DdsTwoProcess, BadUserDataTransportPropertyIsAClearError) {
  const std::string dir = scratch_dir("dds_bad_user_data_value");
  const std::string out = peer_with_profile(
      dir, edited_profile(dir, {{"<value>shm</value>", "<value>udp</value>"}}));
  EXPECT_NE(out.find("property mrac.user_data_transport = 'udp' is not one of 'shm', 'all'"),
            std::string::npos)
      << out;
}

TEST(DdsTwoProcess, SharedMemoryUserDataWithoutAShmTransportIsAClearError) {
  const std::string dir = scratch_dir("dds_bad_user_data_transport");
  const std::string out = peer_with_profile(
      dir, edited_profile(dir, {{"<transport_id>mrac_shm</transport_id>\n          <transport_id>mrac_udp",
                                 "<transport_id>mrac_udp"}}));
  EXPECT_NE(out.find("property mrac.user_data_transport = 'shm' needs a SHM transport"),
            std::string::npos)
      << out;
}

}  // namespace
}  // namespace mrac::test
