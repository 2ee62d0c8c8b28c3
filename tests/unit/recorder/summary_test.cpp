#include "summary.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <utility>

namespace mrac::recorder {
namespace {

TEST(Summary, ARestartReadsBackTheParentTheStartsAndTheCountsOnlyDdsKnows) {
  RecordingSummary s;
  s.parent = {4321, 987654321};
  s.starts = 2;
  s.flush_interval_s = 0.5;
  GapCounter gaps;
  SampleIds ids;
  ids.writer_id = 11;
  ids.participant = 0xABCDEF;
  ids.joint_id = 2;
  ids.has_sequence = true;
  for (const auto& [rtps, receive_ns] : {std::pair<std::int64_t, std::int64_t>{1, 1000},
                                         std::pair<std::int64_t, std::int64_t>{5, 41'000'000}}) {
    ids.writer_sequence = rtps;
    ids.sequence = static_cast<std::uint64_t>(rtps);
    ids.receive_ns = receive_ns;
    gaps.observe(ids);
  }
  TopicSummary state;
  state.topic = "JointState";
  state.sequence_field = "seq";
  state.recorded = 2;
  state.gaps = gaps.totals();
  state.writers = {report_writer(gaps.writers()[0], true, 41'000'000)};
  state.dds_lost = 3;
  state.queue_dropped = 4;
  TopicSummary safety;
  safety.topic = "SafetyState";
  safety.dds_lost = 5;
  s.topics = {state, safety};

  const auto path = std::filesystem::temp_directory_path() /
                    ("mrac_summary_test_" + std::to_string(getpid()) + ".json");
  ASSERT_TRUE(write_summary(path.string(), s).has_value());
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"missing\": 3, \"gaps\": 1"), std::string::npos) << text;
  EXPECT_NE(text.find("\"largest_gap_ms\": 40.999"), std::string::npos) << text;
  EXPECT_NE(text.find("\"queue_dropped\": 4, \"silent_writers\": 0, "), std::string::npos)
      << "the totals: " << text;
  const auto previous = read_previous_run(path.string());
  std::filesystem::remove(path);
  ASSERT_TRUE(previous.has_value());
  EXPECT_EQ(previous->parent, s.parent);
  EXPECT_EQ(previous->starts, 2);
  EXPECT_EQ(previous->dds_lost.at("JointState"), 3u);
  EXPECT_EQ(previous->queue_dropped.at("JointState"), 4u);
  EXPECT_EQ(previous->dds_lost.at("SafetyState"), 5u);
  EXPECT_EQ(previous->participants.at("JointState").at(11), 0xABCDEFu);
  EXPECT_FALSE(previous->participants.contains("SafetyState")) << "it had no writer";
}

TEST(Summary, AWriterSilentForMoreThanASecondWhileAliveIsLosingSamples) {
  GapCounter gaps;
  SampleIds ids;
  ids.writer_id = 3;
  ids.participant = 77;
  for (std::int64_t k = 1; k <= 101; ++k) {  // 100 Hz for 1 s
    ids.writer_sequence = k;
    ids.receive_ns = (k - 1) * 10'000'000;
    gaps.observe(ids);
  }
  const WriterGaps& w = gaps.writers()[0];
  EXPECT_EQ(w.participant, 77u);
  const std::int64_t last_ns = 1'000'000'000;
  const WriterReport quiet = report_writer(w, true, last_ns + 900'000'000);
  EXPECT_FALSE(quiet.silent_while_alive) << "0.9 s is not yet silent";
  const WriterReport silent = report_writer(w, true, last_ns + 3'000'000'000);
  EXPECT_TRUE(silent.silent_while_alive);
  EXPECT_EQ(silent.silence.silent_ns, 3'000'000'000);
  EXPECT_EQ(silent.silence.estimated_missing, 300u) << "3 s at 100 Hz";
  EXPECT_FALSE(report_writer(w, false, last_ns + 3'000'000'000).silent_while_alive)
      << "a writer whose participant left has finished, not lost samples";
}

TEST(Summary, NoFileOrAnotherFileIsNoPreviousRun) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("mrac_summary_test_other_" + std::to_string(getpid()) + ".json");
  EXPECT_FALSE(read_previous_run(path.string()).has_value());
  std::ofstream(path) << "{\"something\": 1}\n";
  EXPECT_FALSE(read_previous_run(path.string()).has_value());
  std::filesystem::remove(path);
}

TEST(Summary, TheParentOfThisProcessIsKnown) {
  const ParentIdentity parent = parent_identity();
  EXPECT_EQ(parent.pid, getppid());
  EXPECT_GT(parent.start_ticks, 0u);
}

}  // namespace
}  // namespace mrac::recorder
