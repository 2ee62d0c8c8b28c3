// mrac-record: every sample of every topic lands in its CSV; a SIGKILL loses at most the
// last flush interval (checked against a second, in-test subscriber).
#include <gtest/gtest.h>

#include <csignal>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "mrac/common/clock.hpp"
#include "mrac/dds/subscriber.hpp"
#include "mrac/service/dds_setup.hpp"
#include "process.hpp"
#include "tools_support.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;

const std::string kRecord = kBin + "/mrac-record";
const std::string kTopicPub = kBin + "/tools_topic_pub";
const char* const kTopics[] = {"JointState",  "JointCommand",  "JointSetpoint", "ControllerStatus",
                               "SafetyState", "MotionRequest", "SafetyCommand", "GatewayStatus"};

std::vector<std::string> lines_of(const std::string& path) {
  std::istringstream in(read_file(path));
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    lines.push_back(line);
  }
  return lines;
}

// The value of column `name` in every data row.
std::vector<std::string> column(const std::vector<std::string>& lines, const std::string& name) {
  std::vector<std::string> values;
  if (lines.empty()) {
    return values;
  }
  std::size_t index = 0;
  std::istringstream header(lines[0]);
  for (std::string field; std::getline(header, field, ',') && field != name;) {
    ++index;
  }
  for (std::size_t i = 1; i < lines.size(); ++i) {
    std::istringstream row(lines[i]);
    std::string field;
    for (std::size_t k = 0; k <= index && std::getline(row, field, ','); ++k) {
    }
    values.push_back(field);
  }
  return values;
}

TEST(Recorder, WritesEverySampleOfEveryTopicWithAFullHeader) {
  const std::string dir = fresh_dir("tools_record_all");
  const std::string domain = std::to_string(test_domain_id(11));
  auto recorder = ChildProcess::start(
      {kRecord, "--out", dir + "/rec", "--domain", domain, "--flush-interval", "0.2"},
      dir + "/record.log");
  auto publisher = ChildProcess::start(
      {kTopicPub, "--topics", "all", "--count", "100", "--rate-hz", "100", "--domain", domain},
      dir + "/pub.log");

  const auto pub_code = publisher.wait_for(60s);
  std::this_thread::sleep_for(300ms);
  const int record_code = recorder.stop();

  ASSERT_TRUE(pub_code.has_value());
  ASSERT_EQ(*pub_code, 0) << read_file(dir + "/pub.log");
  EXPECT_EQ(record_code, 0) << read_file(dir + "/record.log");
  for (const char* topic : kTopics) {
    const auto lines = lines_of(dir + "/rec/" + topic + ".csv");
    EXPECT_EQ(lines.size(), 101u) << topic;
  }
  const auto state = lines_of(dir + "/rec/JointState.csv");
  ASSERT_FALSE(state.empty());
  EXPECT_TRUE(state[0].starts_with(
      "receive_ns,writer_id,writer_sequence,joint_id,seq,stamp_ns,sync_stamp_ns,"))
      << state[0];
  const auto seqs = column(state, "seq");
  ASSERT_EQ(seqs.size(), 100u);
  for (std::size_t i = 0; i < seqs.size(); ++i) {
    EXPECT_EQ(seqs[i], std::to_string(i + 1));
  }
  const auto gateway = lines_of(dir + "/rec/GatewayStatus.csv");
  ASSERT_FALSE(gateway.empty());
  EXPECT_TRUE(contains(gateway[0], ",drives_0_statusword,"));
  EXPECT_TRUE(contains(gateway[0], ",drives_3_rejected_commands,"));
  EXPECT_EQ(column(gateway, "drives_3_statusword").back(), std::to_string(0x0237));
  const auto motion = lines_of(dir + "/rec/MotionRequest.csv");
  EXPECT_TRUE(contains(motion[0], ",goal_position_rad_0,") &&
              contains(motion[0], ",goal_position_rad_3,"));
  EXPECT_EQ(column(motion, "goal_position_rad_2").back(), "0.3");
  const auto safety = lines_of(dir + "/rec/SafetyState.csv");
  EXPECT_TRUE(safety.back().ends_with(",\"test, \"\"quoted\"\"\"")) << safety.back();
  EXPECT_TRUE(contains(read_file(dir + "/record.log"), "dropped 0"));
}

TEST(Recorder, ASigkillLosesAtMostTheLastFlushInterval) {
  const std::string dir = fresh_dir("tools_record_kill");
  const unsigned domain = test_domain_id(12);
  constexpr double kFlushInterval_s = 0.2;
  constexpr double kSlack_s = 0.6;
  // The in-test subscriber: what the recorder should have seen, with our receive times.
  service::CommonOptions common;
  common.root = MRAC_SOURCE_DIR;
  common.domain_id = domain;
  auto participant = service::make_participant(common, "recorder_test");
  ASSERT_TRUE(participant.has_value()) << participant.error().message;
  std::mutex mutex;
  std::vector<std::pair<std::uint64_t, std::int64_t>> seen;  // seq, monotonic receive ns
  dds::SubscriberCallbacks<msg::JointState> callbacks;
  callbacks.on_sample = [&](const msg::JointState& s, const dds::SampleMeta&) {
    std::lock_guard lock(mutex);
    seen.emplace_back(s.seq(), monotonic_ns());
  };
  dds::TopicQos qos;
  qos.preset = dds::QosPreset::kRecord;
  auto reader = dds::Subscriber<msg::JointState>::create(**participant, qos, callbacks);
  ASSERT_TRUE(reader.has_value()) << reader.error().message;

  auto recorder = ChildProcess::start({kRecord, "--out", dir + "/rec", "--domain",
                                       std::to_string(domain), "--flush-interval", "0.2"},
                                      dir + "/record.log");
  std::this_thread::sleep_for(1s);  // the recorder's readers exist before the writer matches
  auto publisher = ChildProcess::start({kTopicPub, "--topics", "JointState", "--count", "500",
                                        "--rate-hz", "100", "--domain", std::to_string(domain)},
                                       dir + "/pub.log");
  const auto count_seen = [&] {
    std::lock_guard lock(mutex);
    return seen.size();
  };
  ASSERT_TRUE(wait_until([&] { return count_seen() >= 250; }, 30s));

  recorder.signal(SIGKILL);
  const std::int64_t kill_ns = monotonic_ns();
  ASSERT_TRUE(recorder.wait_for(5s).has_value());
  publisher.wait_for(30s);

  const std::string text = read_file(dir + "/rec/JointState.csv");
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');  // whole rows only
  const auto rows = lines_of(dir + "/rec/JointState.csv");
  std::set<std::string> recorded;
  for (const auto& seq : column(rows, "seq")) {
    recorded.insert(seq);
  }
  // Every sample seen more than one flush interval before the kill must be in the file; the
  // slack absorbs scheduling delays on a loaded 2-core machine (the bound stays 4x the
  // interval, far below what a recorder without periodic flushes would lose).
  const std::int64_t safe_before_ns =
      kill_ns - static_cast<std::int64_t>((kFlushInterval_s + kSlack_s) * 1e9);
  std::size_t must_have = 0;
  std::size_t missing = 0;
  std::size_t seen_before_kill = 0;
  {
    std::lock_guard lock(mutex);
    for (const auto& [seq, received_ns] : seen) {
      seen_before_kill += received_ns < kill_ns ? 1U : 0U;
      if (received_ns < safe_before_ns) {
        ++must_have;
        missing += recorded.contains(std::to_string(seq)) ? 0U : 1U;
      }
    }
  }
  EXPECT_GT(must_have, 150u);
  EXPECT_EQ(missing, 0u) << "of " << must_have;
  const std::size_t lost = seen_before_kill - std::min(seen_before_kill, recorded.size());
  std::printf(
      "recorder SIGKILL: %zu samples seen before the kill, %zu in the file, %zu lost "
      "(flush interval %.1f s = %.0f samples at 100 Hz)\n",
      seen_before_kill, recorded.size(), lost, kFlushInterval_s, kFlushInterval_s * 100);
  EXPECT_LE(lost, static_cast<std::size_t>((kFlushInterval_s + kSlack_s) * 100));
}

TEST(Recorder, MissingOutIsAClearError) {
  const std::string dir = fresh_dir("tools_record_bad");
  const auto result =
      run({kRecord, "--domain", std::to_string(test_domain_id(13))}, 20s, dir + "/record.log");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_TRUE(contains(result.output, "--out is required")) << result.output;
}

}  // namespace
}  // namespace mrac::test
