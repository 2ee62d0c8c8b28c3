// Two processes exchange JointState through the loopback profile (issue 2).
#include <gtest/gtest.h>

#include <string>

#include "process.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;

const std::string kPeer = std::string(MRAC_BIN_DIR) + "/dds_peer";

TEST(DdsTwoProcess, FiveHundredSamplesAt100HzInOrderWithoutDeadlineMiss) {
  const std::string dir = scratch_dir("dds_two_process");
  const std::string domain = std::to_string(test_domain_id(1));
  auto sub = ChildProcess::start({kPeer, "--role", "sub", "--count", "500", "--deadline-ms", "30",
                                  "--timeout-s", "40", "--domain", domain},
                                 dir + "/sub.log");
  auto pub = ChildProcess::start({kPeer, "--role", "pub", "--count", "500", "--rate-hz", "100",
                                  "--deadline-ms", "30", "--domain", domain},
                                 dir + "/pub.log");
  const auto sub_code = sub.wait_for(60s);
  const auto pub_code = pub.wait_for(10s);
  const std::string sub_log = read_file(dir + "/sub.log");
  ASSERT_TRUE(sub_code.has_value()) << "subscriber did not finish: " << sub_log;
  EXPECT_EQ(*sub_code, 0) << sub_log;
  EXPECT_NE(sub_log.find("received 500 of 500, out_of_order 0"), std::string::npos) << sub_log;
  ASSERT_TRUE(pub_code.has_value());
  EXPECT_EQ(*pub_code, 0) << read_file(dir + "/pub.log");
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

}  // namespace
}  // namespace mrac::test
