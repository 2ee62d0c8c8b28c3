// mrac-record started again into its recording: by the same parent (as the launcher restarts
// it) it appends and counts the samples missed meanwhile; by another parent (a new run) it
// starts a new recording.
#include <gtest/gtest.h>

#include <csignal>
#include <sstream>
#include <string>
#include <vector>

#include "process.hpp"
#include "tools_support.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;

const std::string kRecord = kBin + "/mrac-record";
const std::string kTopicPub = kBin + "/tools_topic_pub";

// The data rows' writer_sequence values (column 3) of a recorded CSV.
std::vector<long> sequences(const std::string& path) {
  std::vector<long> out;
  std::istringstream in(read_file(path));
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    const auto first = line.find(',');
    const auto second = line.find(',', first + 1);
    out.push_back(std::stol(line.substr(second + 1)));
  }
  return out;
}

double number(const std::string& json, const std::string& key) {
  const std::string needle = "\"" + key + "\": ";
  const auto at = json.find(needle);
  return at == std::string::npos ? -1.0 : std::stod(json.substr(at + needle.size()));
}

TEST(RecorderRestart, TheSameParentAppendsAndCountsTheGapAnotherParentStartsAgain) {
  const std::string dir = fresh_dir("tools_record_restart");
  const std::string domain = std::to_string(test_domain_id(14));
  const std::string csv = dir + "/rec/JointState.csv";
  const std::vector<std::string> record = {
      kRecord, "--out", dir + "/rec", "--domain", domain, "--flush-interval", "0.2"};
  auto first = ChildProcess::start(record, dir + "/record1.log");
  std::this_thread::sleep_for(1s);  // the recorder's readers exist before the writer matches
  auto publisher = ChildProcess::start({kTopicPub, "--topics", "JointState", "--count", "600",
                                        "--rate-hz", "100", "--domain", domain},
                                       dir + "/pub.log");
  ASSERT_TRUE(wait_until([&] { return sequences(csv).size() >= 150; }, 30s));
  first.signal(SIGKILL);
  ASSERT_TRUE(first.wait_for(5s).has_value());
  const std::string before = read_file(csv);
  const auto recorded_before = sequences(csv);
  std::this_thread::sleep_for(500ms);  // samples the recorder misses

  auto second = ChildProcess::start(record, dir + "/record2.log");  // same parent: this test
  ASSERT_TRUE(publisher.wait_for(30s).has_value());
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(second.stop(), 0) << read_file(dir + "/record2.log");

  const std::string after = read_file(csv);
  EXPECT_TRUE(after.starts_with(before.substr(0, before.rfind('\n') + 1)))
      << "the restart did not keep the rows";
  const auto all = sequences(csv);
  ASSERT_GT(all.size(), recorded_before.size());
  long missing = 0;
  long across = 0;
  for (std::size_t i = 1; i < all.size(); ++i) {
    ASSERT_GT(all[i], all[i - 1]) << "row " << i;
    missing += all[i] - all[i - 1] - 1;
    if (i == recorded_before.size()) {
      across = all[i] - all[i - 1] - 1;
    }
  }
  EXPECT_GE(across, 40) << "0.5 s at 100 Hz were missed";
  const std::string summary = read_file(dir + "/rec/summary.json");
  EXPECT_EQ(number(summary, "starts"), 2.0) << summary;
  EXPECT_EQ(number(summary, "missing"), static_cast<double>(missing)) << summary;
  EXPECT_EQ(number(summary, "missing_across_restart"), static_cast<double>(across)) << summary;
  EXPECT_TRUE(contains(summary, "\"complete\": true"));
  EXPECT_TRUE(contains(read_file(dir + "/record2.log"), "start 2 of this recording"));

  // Another parent (a shell): a new recording, truncated.
  const auto third =
      run({"/bin/sh", "-c",
           kRecord + " --out " + dir + "/rec --domain " + domain +
               " --flush-interval 0.2 & pid=$!; sleep 1; kill -TERM $pid; wait $pid"},
          20s, dir + "/record3.log");
  EXPECT_EQ(third.exit_code, 0) << third.output;
  EXPECT_TRUE(sequences(csv).empty()) << "a new run did not start a new recording";
  EXPECT_EQ(number(read_file(dir + "/rec/summary.json"), "starts"), 1.0);
}

}  // namespace
}  // namespace mrac::test
