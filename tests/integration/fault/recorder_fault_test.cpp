// The recorder under faults (docs/safety.md): a SIGSTOP loses samples, and the recorder must
// say how many, per topic and per writer, in its log and in recording/summary.json; a SIGKILL
// loses at most the last flush interval, and the launcher's restart appends to the recording
// instead of truncating it, with the samples missed meanwhile counted as a gap.
#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <thread>

#include "fault_run.hpp"
#include "mrac/common/clock.hpp"
#include "system_run.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;
constexpr int kRunning = 2;
const char* const kTopics[] = {"JointState",  "JointCommand",  "JointSetpoint", "ControllerStatus",
                               "SafetyState", "MotionRequest", "SafetyCommand", "GatewayStatus"};

// What the CSV itself shows missing: per writer, the jumps in the RTPS sequence numbers.
struct CsvGaps {
  double missing = 0;
  double gaps = 0;
  double largest = 0;
  double largest_span_ms = 0;
};
CsvGaps csv_gaps(const std::vector<Row>& rows) {
  CsvGaps out;
  std::map<double, std::pair<double, double>> last;  // writer_id -> sequence, receive_ns
  for (const auto& r : rows) {
    const double writer = r.at("writer_id");
    const double sequence = r.at("writer_sequence");
    const auto it = last.find(writer);
    if (it != last.end() && sequence > it->second.first + 1) {
      const double missing = sequence - it->second.first - 1;
      out.missing += missing;
      out.gaps += 1;
      if (missing > out.largest) {
        out.largest = missing;
        out.largest_span_ms = (r.at("receive_ns") - it->second.second) * 1e-6;
      }
    }
    last[writer] = {sequence, r.at("receive_ns")};
  }
  return out;
}

// A number of one topic's entry in summary.json (NaN when absent).
double topic_number(const std::string& json, const std::string& topic, const std::string& key) {
  const auto at = json.find("{\"topic\": \"" + topic + "\"");
  const std::string needle = "\"" + key + "\": ";
  const auto pos = at == std::string::npos ? at : json.find(needle, at);
  return pos == std::string::npos ? NAN : std::strtod(json.c_str() + pos + needle.size(), nullptr);
}

double top_number(const std::string& json, const std::string& key) {
  const std::string needle = "\"" + key + "\": ";
  const auto pos = json.find(needle);
  return pos == std::string::npos ? NAN : std::strtod(json.c_str() + pos + needle.size(), nullptr);
}

// The recorder's count of missing samples in its last "recorded ..." or periodic line.
std::vector<double> logged_missing(const std::string& log, const std::string& line_start) {
  std::vector<double> out;
  const std::regex line(line_start + ".*missing ([0-9]+) samples in [0-9]+ gaps");
  for (auto it = std::sregex_iterator(log.begin(), log.end(), line); it != std::sregex_iterator();
       ++it) {
    out.push_back(std::stod((*it)[1]));
  }
  return out;
}

// Every topic: the summary's missing count is what the CSV shows missing.
void expect_summary_matches_csv(const FaultRun& run, const std::string& summary) {
  for (const char* topic : kTopics) {
    const CsvGaps csv = csv_gaps(run.rows(topic));
    EXPECT_EQ(topic_number(summary, topic, "missing"), csv.missing) << topic;
    EXPECT_EQ(topic_number(summary, topic, "gaps"), csv.gaps) << topic;
    EXPECT_EQ(topic_number(summary, topic, "recorded"), static_cast<double>(run.rows(topic).size()))
        << topic;
  }
}

TEST(RecorderFault, ASigstopIsReportedAsAGapOfItsLengthNotAsNothingDropped) {
  const std::string name = "fault_recorder_sigstop";
  FaultRun run({name, {"--law", "mrac", "--duration", "60", "--rate", "100"}, 41});
  ASSERT_TRUE(run.wait_for_state(kRunning, 60s));
  std::this_thread::sleep_for(3s);
  const pid_t recorder = run.pid("recorder");
  ASSERT_GT(recorder, 0);
  const auto stop_ns = static_cast<double>(realtime_ns());
  ASSERT_EQ(::kill(recorder, SIGSTOP), 0);
  std::this_thread::sleep_for(2s);
  ASSERT_EQ(::kill(recorder, SIGCONT), 0);
  const auto cont_ns = static_cast<double>(realtime_ns());
  std::this_thread::sleep_for(6s);  // a periodic status line (every 5 s) after the gap
  ASSERT_TRUE(run.finish().has_value());
  EXPECT_EQ(run.starts("recorder"), 1);

  const std::string summary = read_file(run.out() + "/recording/summary.json");
  ASSERT_FALSE(summary.empty());
  expect_summary_matches_csv(run, summary);
  const double missing = top_number(summary, "missing");
  const double silent = top_number(summary, "silent_writers");
  report(name, "samples_missing_all_topics", missing, "count");
  report(name, "dds_sample_lost", top_number(summary, "dds_lost"), "count");
  report(name, "writers_silent_after_sigcont", silent, "count");
  EXPECT_GT(missing, 0.0) << "2 s stopped at 100 Hz, and nothing missing?";
  // The 100 Hz loop topics, writer by writer: a writer heard again after SIGCONT has one gap
  // of about the 2 s stopped (at most 200 of its cycles); one never heard again (seen: the
  // gateway's JointState over shared memory, in 1 run of 4) is reported alive but silent.
  const double stopped_ms = (cont_ns - stop_ns) * 1e-6;
  for (const char* topic : {"JointState", "JointCommand", "JointSetpoint"}) {
    std::map<double, std::vector<Row>> by_writer;
    for (auto& r : run.rows(topic)) {
      by_writer[r.at("writer_id")].push_back(r);
    }
    ASSERT_EQ(by_writer.size(), 4u) << topic;
    double not_resumed = 0;
    for (const auto& [writer, rows] : by_writer) {
      if (rows.back().at("receive_ns") < cont_ns) {
        ++not_resumed;
        continue;
      }
      const CsvGaps gaps = csv_gaps(rows);
      report_ms(name, std::string(topic) + "_largest_gap", gaps.largest_span_ms);
      report(name, std::string(topic) + "_largest_gap", gaps.largest, "samples");
      EXPECT_GE(gaps.largest_span_ms, 0.5 * stopped_ms) << topic;
      EXPECT_LE(gaps.largest_span_ms, stopped_ms + 1500.0) << topic;
      EXPECT_GT(gaps.largest, 0.0) << topic;
      EXPECT_LE(gaps.largest, stopped_ms / 10.0 + 20.0) << topic;
    }
    report(name, std::string(topic) + "_writers_not_resumed", not_resumed, "count");
    EXPECT_EQ(topic_number(summary, topic, "silent_writers"), not_resumed)
        << topic << ": a writer never heard again must be reported as silent while alive";
  }

  // The log says so, periodically and at the exit, with the summary's count.
  const std::string log = run.log("recorder");
  const auto periodic = logged_missing(log, "recording: ");
  ASSERT_FALSE(periodic.empty()) << log;
  EXPECT_GT(periodic.back(), 0.0) << log;
  const auto final_lines = logged_missing(log, "recorded ");
  ASSERT_EQ(final_lines.size(), 1u) << log;
  EXPECT_EQ(final_lines.back(), missing) << log;
  EXPECT_NE(log.find("JointCommand writer"), std::string::npos) << "no per-writer line:\n" << log;
  if (silent > 0) {
    EXPECT_NE(log.find("alive but silent"), std::string::npos) << log;
  }
}

TEST(RecorderFault, ASigkillLosesAtMostOneSecondAndTheRestartAppendsAndCountsTheGap) {
  const std::string name = "fault_recorder_sigkill";
  FaultRunOptions options{name, {"--law", "mrac", "--duration", "60", "--rate", "100"}, 42};
  options.restart = {"recorder"};
  FaultRun run(options);
  ASSERT_TRUE(run.wait_for_state(kRunning, 60s));
  std::this_thread::sleep_for(5s);
  const pid_t recorder = run.pid("recorder");
  ASSERT_GT(recorder, 0);
  ASSERT_EQ(::kill(recorder, SIGKILL), 0);
  const auto kill_ns = static_cast<double>(realtime_ns());
  // What the killed recorder left, in whole rows: nothing writes these files until the restart.
  std::map<std::string, std::string> before;
  for (const char* topic : kTopics) {
    const std::string text = read_file(run.out() + "/recording/" + topic + ".csv");
    before[topic] = text.substr(0, text.rfind('\n') + 1);
  }
  const auto killed = std::chrono::steady_clock::now();
  while (run.starts("recorder") < 2 && std::chrono::steady_clock::now() - killed < 20s) {
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_EQ(run.starts("recorder"), 2) << "the recorder was not restarted";
  std::this_thread::sleep_for(5s);
  ASSERT_TRUE(run.finish().has_value());

  // Every whole row written before the kill is still there, in front of the new ones.
  for (const char* topic : kTopics) {
    const std::string now = read_file(run.out() + "/recording/" + topic + ".csv");
    EXPECT_TRUE(now.starts_with(before[topic])) << topic << ": the restart did not keep the rows";
  }
  const std::string summary = read_file(run.out() + "/recording/summary.json");
  // Each writer recorded before the kill is heard again after the restart, or reported as
  // alive but silent (seen: no loop topic reached a restarted recorder over shared memory).
  double silent_writers = 0;
  for (const char* topic : {"JointState", "JointCommand", "JointSetpoint", "ControllerStatus",
                            "SafetyState", "GatewayStatus"}) {
    const std::string path = run.out() + "/" + topic + "_before.csv";
    { std::ofstream(path) << before[topic]; }
    const auto old_rows = read_csv(path);
    const auto rows = run.rows(topic);
    std::set<double> old_writers;
    std::set<double> heard_again;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      (i < old_rows.size() ? old_writers : heard_again).insert(rows[i].at("writer_id"));
    }
    double not_heard = 0;
    for (const double writer : old_writers) {
      not_heard += heard_again.contains(writer) ? 0 : 1;
    }
    silent_writers += not_heard;
    report(name, std::string(topic) + "_writers_not_heard_after_restart", not_heard, "count");
    EXPECT_EQ(topic_number(summary, topic, "silent_writers"), not_heard)
        << topic << ": a writer not heard again must be reported as silent while alive";
  }
  const auto before_path = run.out() + "/before_JointState.csv";
  { std::ofstream(before_path) << before["JointState"]; }
  const auto old_rows = read_csv(before_path);
  ASSERT_GT(old_rows.size(), 4u * 100u * 4u) << "at least 4 s recorded before the kill";
  const double recorded_s =
      (old_rows.back().at("receive_ns") - old_rows.front().at("receive_ns")) * 1e-9;
  const double lost_ms = (kill_ns - old_rows.back().at("receive_ns")) * 1e-6;
  report(name, "recorded_before_kill", recorded_s, "s");
  report_ms(name, "lost_before_kill", lost_ms);
  EXPECT_LE(lost_ms, 1000.0) << "flush interval 0.5 s";

  // The gap across the restart, per JointState writer: from its last row before the kill to
  // its first after the restart.
  const auto rows = run.rows("JointState");
  std::map<double, double> last_before;  // writer -> writer_sequence
  for (const auto& r : old_rows) {
    last_before[r.at("writer_id")] = r.at("writer_sequence");
  }
  std::map<double, double> first_after;
  double gap_ms = NAN;
  for (std::size_t i = old_rows.size(); i < rows.size(); ++i) {
    const double writer = rows[i].at("writer_id");
    if (last_before.contains(writer) && !first_after.contains(writer)) {
      first_after[writer] = rows[i].at("writer_sequence");
      if (std::isnan(gap_ms)) {
        gap_ms = (rows[i].at("receive_ns") - old_rows.back().at("receive_ns")) * 1e-6;
      }
    }
  }
  double across = 0;
  for (const auto& [writer, sequence] : first_after) {
    across += sequence - last_before[writer] - 1;
  }
  report(name, "joint_state_missing_across_restart", across, "count");
  report_ms(name, "joint_state_gap_across_restart", gap_ms);
  EXPECT_EQ(topic_number(summary, "JointState", "missing_across_restart"), across) << summary;
  if (!first_after.empty()) {
    EXPECT_GT(across, 0.0);
    // The kill, the launcher's 0.5 s backoff, the start and the matching of the new readers.
    EXPECT_LT(gap_ms, 10000.0);
  }
  EXPECT_TRUE(top_number(summary, "missing") > 0.0 || silent_writers > 0.0)
      << "the restart lost samples, and nothing says so";

  EXPECT_EQ(top_number(summary, "starts"), 2.0) << summary;
  EXPECT_NE(summary.find("\"complete\": true"), std::string::npos);
  expect_summary_matches_csv(run, summary);
  // The latched SafetyState the new reader gets again is not recorded twice.
  std::map<double, double> last_counter;
  for (const auto& r : run.rows("SafetyState")) {
    const auto it = last_counter.find(r.at("writer_id"));
    if (it != last_counter.end()) {
      EXPECT_GT(r.at("counter"), it->second) << "SafetyState recorded twice";
    }
    last_counter[r.at("writer_id")] = r.at("counter");
  }
  const std::string log = run.log("recorder");
  EXPECT_NE(log.find("start 2 of this recording"), std::string::npos) << log;
  const auto final_lines = logged_missing(log, "recorded ");
  ASSERT_EQ(final_lines.size(), 1u) << log;
  EXPECT_EQ(final_lines.back(), top_number(summary, "missing"));
  if (silent_writers > 0) {
    EXPECT_NE(log.find("alive but silent"), std::string::npos) << log;
  }
}

}  // namespace
}  // namespace mrac::test
