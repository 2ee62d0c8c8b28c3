// Two processes exchange JointState through the loopback profile (issue 2).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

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

PeerRun pub_sub(const std::string& dir, const std::string& domain, const std::string& count) {
  auto sub = ChildProcess::start({kPeer, "--role", "sub", "--count", count, "--deadline-ms", "30",
                                  "--timeout-s", "40", "--domain", domain},
                                 dir + "/sub.log");
  auto pub = ChildProcess::start({kPeer, "--role", "pub", "--count", count, "--rate-hz", "100",
                                  "--deadline-ms", "30", "--domain", domain},
                                 dir + "/pub.log");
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

// The profile's mrac.user_data_transport = shm: samples between processes on this host go over
// shared memory only. Before, Fast DDS 2.9.1 sent every sample over UDP as well.
TEST(DdsTwoProcess, SamplesGoOverSharedMemoryAndOnlyDiscoveryOverUdp) {
  if (!tshark_installed()) {
    GTEST_SKIP() << "tshark is not installed (deploy/test.sh installs it): no capture check";
  }
  const std::string dir = scratch_dir("dds_shm_only");
  const unsigned domain = test_domain_id(3);
  // Every RTPS port of the domain: 7400 + 250 * domain + [0, 250).
  const unsigned first_port = 7400 + 250 * domain;
  const auto probe_port = static_cast<std::uint16_t>(first_port + 249);
  std::string error;
  auto capture = LoopbackCapture::start(dir,
                                        "udp portrange " + std::to_string(first_port) + "-" +
                                            std::to_string(first_port + 249),
                                        probe_port, error);
  ASSERT_TRUE(capture.has_value()) << error;
  const PeerRun r = pub_sub(dir, std::to_string(domain), "200");
  capture->stop();
  ASSERT_TRUE(r.sub_code.has_value()) << r.sub_log;
  EXPECT_EQ(*r.sub_code, 0) << r.sub_log;
  EXPECT_NE(r.sub_log.find("received 200 of 200, out_of_order 0"), std::string::npos) << r.sub_log;

  // Writer entity ids of every DATA / DATA_FRAG submessage: builtin ones end in c2/c3,
  // user writers' (JointState) in 02/03.
  const RunResult ids = capture->read(
      {"-Y", "rtps.sm.id == 0x15 || rtps.sm.id == 0x16", "-T", "fields", "-e",
       "rtps.sm.wrEntityId"},
      "writer_ids.txt");
  ASSERT_EQ(ids.exit_code, 0) << ids.output.substr(0, 2000);
  std::size_t builtin = 0;
  std::size_t user = 0;
  std::istringstream lines(ids.output);
  for (std::string line; std::getline(lines, line);) {
    for (std::size_t at = line.find("0x"); at != std::string::npos; at = line.find("0x", at + 2)) {
      const std::string kind = line.substr(at + 8, 2);
      (kind == "c2" || kind == "c3" ? builtin : user) += 1;
    }
  }
  std::printf("UDP DATA submessages in the domain's ports: %zu discovery, %zu user\n", builtin,
              user);
  EXPECT_GT(builtin, 0U) << "the capture saw discovery, so it worked";
  EXPECT_EQ(user, 0U) << "samples went over UDP: " << ids.output.substr(0, 2000);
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

// The loopback profile with `from` replaced by `to`, written to `dir`.
std::string edited_profile(const std::string& dir, const std::string& from, const std::string& to) {
  std::string xml = read_file(std::string(MRAC_SOURCE_DIR) + "/deploy/dds/loopback.xml");
  const auto at = xml.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) {
    xml.replace(at, from.size(), to);
  }
  const std::string path = dir + "/profile.xml";
  std::ofstream(path) << xml;
  return path;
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
      dir, edited_profile(dir, "<value>shm</value>", "<value>udp</value>"));
  EXPECT_NE(out.find("property mrac.user_data_transport = 'udp' is not one of 'shm', 'all'"),
            std::string::npos)
      << out;
}

TEST(DdsTwoProcess, SharedMemoryUserDataWithoutAShmTransportIsAClearError) {
  const std::string dir = scratch_dir("dds_bad_user_data_transport");
  const std::string out = peer_with_profile(
      dir, edited_profile(dir, "<transport_id>mrac_shm</transport_id>\n          <transport_id>",
                          "<transport_id>"));
  EXPECT_NE(out.find("property mrac.user_data_transport = 'shm' needs a SHM transport"),
            std::string::npos)
      << out;
}

}  // namespace
}  // namespace mrac::test
