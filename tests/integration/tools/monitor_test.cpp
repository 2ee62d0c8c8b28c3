// mrac-monitor --once: a snapshot for scripts, discovered purely through DDS.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "process.hpp"
#include "tools_support.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;

const std::string kMonitor = kBin + "/mrac-monitor";
const std::string kTopicPub = kBin + "/tools_topic_pub";

TEST(Monitor, OnceWithNothingRunningPrintsSafetyUnknownAndExits1NamingDomainAndProfile) {
  const std::string dir = fresh_dir("tools_monitor_none");
  const auto start = std::chrono::steady_clock::now();

  const auto result = run({kMonitor, "--once", "--domain", std::to_string(test_domain_id(21))}, 20s,
                          dir + "/monitor.log");

  const auto elapsed = std::chrono::steady_clock::now() - start;
  EXPECT_EQ(result.exit_code, 1) << result.output;
  EXPECT_TRUE(contains(result.output, "--domain")) << result.output;
  EXPECT_TRUE(contains(result.output, "--dds-profile")) << result.output;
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

TEST(Monitor, TheSafetyLineOfALatchedFaultCarriesItsCauseAndTheRemedy) {
  const std::string dir = fresh_dir("tools_monitor_fault");
  const std::string domain = std::to_string(test_domain_id(26));
  auto publisher =
      ChildProcess::start({kTopicPub, "--topics", "SafetyState", "--count", "0", "--rate-hz", "20",
                           "--state", "5", "--reason", "controller silent", "--domain", domain},
                          dir + "/pub.log");

  const auto result = run({kMonitor, "--once", "--discovery-timeout", "2", "--domain", domain}, 20s,
                          dir + "/monitor.log");
  const int pub_code = publisher.stop();

  EXPECT_EQ(result.exit_code, 0) << result.output;
  EXPECT_TRUE(
      contains(result.output, "\nsafety: FAULT latched (controller silent) -> mrac-move --reset\n"))
      << result.output;
  EXPECT_EQ(pub_code, 0) << read_file(dir + "/pub.log");
}

TEST(Monitor, JsonPrintsOneObjectPerSnapshotOnOneLine) {
  const std::string dir = fresh_dir("tools_monitor_json");
  const std::string domain = std::to_string(test_domain_id(27));
  auto publisher = ChildProcess::start(
      {kTopicPub, "--topics", "SafetyState,JointState", "--count", "0", "--rate-hz", "20",
       "--state", "2", "--position-deg", "12.5", "--domain", domain},
      dir + "/pub.log");

  const auto once =
      run({kMonitor, "--once", "--json", "--discovery-timeout", "2", "--domain", domain}, 20s,
          dir + "/once.log");
  auto live = ChildProcess::start({kMonitor, "--json", "--refresh-hz", "10", "--domain", domain},
                                  dir + "/live.log");
  const bool three_lines = wait_until(
      [&] {
        const std::string text = read_file(dir + "/live.log");
        return std::count(text.begin(), text.end(), '\n') >= 3;
      },
      10s);
  live.signal(SIGINT);
  EXPECT_EQ(live.wait_for(10s).value_or(-1), 0);
  const int pub_code = publisher.stop();

  EXPECT_EQ(once.exit_code, 0) << once.output;
  ASSERT_EQ(std::count(once.output.begin(), once.output.end(), '\n'), 1) << once.output;
  EXPECT_TRUE(once.output.starts_with("{\"domain\":" + domain + ",")) << once.output;
  EXPECT_TRUE(contains(once.output, "\"name\":\"RUNNING\"")) << once.output;
  EXPECT_TRUE(contains(once.output, "\"reason\":\"test, \\\"quoted\\\"\"")) << once.output;
  EXPECT_TRUE(contains(once.output, "{\"joint\":1,\"state\":{\"position_deg\":12.5,"))
      << once.output;
  EXPECT_TRUE(contains(once.output, "{\"joint\":2,\"state\":null,")) << once.output;
  EXPECT_TRUE(once.output.ends_with("}\n")) << once.output;
  ASSERT_TRUE(three_lines) << read_file(dir + "/live.log");
  const std::string text = read_file(dir + "/live.log");
  EXPECT_EQ(text.find('\x1b'), std::string::npos) << text;
  for (std::size_t start = 0, end; (end = text.find('\n', start)) != std::string::npos;
       start = end + 1) {
    const std::string line = text.substr(start, end - start);
    EXPECT_TRUE(line.starts_with("{\"domain\":") && line.ends_with("}")) << line;
  }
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

// A restarted process is a new DDS participant writing its topic: the monitor counts it on
// the line it affects (here the supervisor, on the safety line, and in --json).
TEST(Monitor, ARestartedWriterIsShownAsARestart) {
  const std::string dir = fresh_dir("tools_monitor_restart");
  const std::string domain = std::to_string(test_domain_id(28));
  const std::vector<std::string> pub = {kTopicPub, "--topics", "SafetyState", "--count", "0",
                                        "--rate-hz", "20", "--state", "2", "--domain", domain};
  auto live = ChildProcess::start({kMonitor, "--json", "--refresh-hz", "10", "--domain", domain},
                                  dir + "/live.log");
  auto first = ChildProcess::start(pub, dir + "/pub1.log");
  const auto seen = [&](const std::string& text) {
    return wait_until([&] { return contains(read_file(dir + "/live.log"), text); }, 10s);
  };
  EXPECT_TRUE(seen("\"supervisor_restarts\":0")) << read_file(dir + "/live.log");
  EXPECT_EQ(first.stop(), 0);
  auto second = ChildProcess::start(pub, dir + "/pub2.log");
  EXPECT_TRUE(seen("\"supervisor_restarts\":1")) << read_file(dir + "/live.log");
  live.signal(SIGINT);
  EXPECT_EQ(live.wait_for(10s).value_or(-1), 0);

  const auto once = run({kMonitor, "--once", "--discovery-timeout", "2", "--domain", domain}, 20s,
                        dir + "/once.log");
  EXPECT_EQ(second.stop(), 0);
  EXPECT_EQ(once.exit_code, 0) << once.output;
  EXPECT_FALSE(contains(once.output, "restarted")) << "a new monitor saw one writer only";
}

}  // namespace
}  // namespace mrac::test
