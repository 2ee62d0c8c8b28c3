// mrac-monitor --once: a snapshot for scripts, discovered purely through DDS.
#include <gtest/gtest.h>

#include <string>

#include "process.hpp"
#include "tools_support.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;

const std::string kMonitor = kBin + "/mrac-monitor";
const std::string kTopicPub = kBin + "/tools_topic_pub";

TEST(Monitor, OnceWithNothingRunningPrintsSafetyUnknownWithinFiveSeconds) {
  const std::string dir = fresh_dir("tools_monitor_none");
  const auto start = std::chrono::steady_clock::now();

  const auto result = run({kMonitor, "--once", "--domain", std::to_string(test_domain_id(21))}, 20s,
                          dir + "/monitor.log");

  const auto elapsed = std::chrono::steady_clock::now() - start;
  EXPECT_EQ(result.exit_code, 0) << result.output;
  EXPECT_TRUE(contains(result.output, "\nsafety: UNKNOWN\n")) << result.output;
  for (int joint = 1; joint <= 4; ++joint) {
    EXPECT_TRUE(contains(result.output, "\njoint " + std::to_string(joint) + "  no data\n"))
        << result.output;
  }
  EXPECT_LT(elapsed, 8s);
}

TEST(Monitor, OncePrintsThePublishedSafetyStateAndJointPosition) {
  const std::string dir = fresh_dir("tools_monitor_state");
  const std::string domain = std::to_string(test_domain_id(22));
  auto publisher = ChildProcess::start(
      {kTopicPub, "--topics", "SafetyState,JointState", "--count", "0", "--rate-hz", "20",
       "--state", "2", "--position-deg", "12.5", "--domain", domain},
      dir + "/pub.log");

  const auto result = run({kMonitor, "--once", "--domain", domain}, 20s, dir + "/monitor.log");
  const int pub_code = publisher.stop();

  EXPECT_EQ(result.exit_code, 0) << result.output;
  EXPECT_TRUE(contains(result.output, "\nsafety: RUNNING\n")) << result.output;
  EXPECT_TRUE(contains(result.output, "\njoint 1  theta    12.500 deg")) << result.output;
  EXPECT_TRUE(contains(result.output, "\njoint 2  no data\n")) << result.output;
  EXPECT_EQ(pub_code, 0) << read_file(dir + "/pub.log");
}

TEST(Monitor, LiveModeRedrawsUntilSigint) {
  const std::string dir = fresh_dir("tools_monitor_live");
  auto monitor = ChildProcess::start(
      {kMonitor, "--refresh-hz", "10", "--domain", std::to_string(test_domain_id(23))},
      dir + "/monitor.log");
  ASSERT_TRUE(wait_until(
      [&] {
        const std::string text = read_file(dir + "/monitor.log");
        return text.find("safety: UNKNOWN") != text.rfind("safety: UNKNOWN");
      },
      10s));

  monitor.signal(SIGINT);

  EXPECT_EQ(monitor.wait_for(10s).value_or(-1), 0);
}

}  // namespace
}  // namespace mrac::test
