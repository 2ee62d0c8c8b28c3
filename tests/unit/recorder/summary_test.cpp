#include "summary.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace mrac::recorder {
namespace {

TEST(Summary, ARestartReadsBackTheParentTheStartsAndTheCountsOnlyDdsKnows) {
  RecordingSummary s;
  s.parent = {4321, 987654321};
  s.starts = 2;
  s.flush_interval_s = 0.5;
  GapCounter gaps;
  gaps.observe({11, 1, 2, true, 1, 1000});
  gaps.observe({11, 5, 2, true, 5, 41'000'000});
  TopicSummary state;
  state.topic = "JointState";
  state.sequence_field = "seq";
  state.recorded = 2;
  state.gaps = gaps.totals();
  state.writers = gaps.writers();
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
  const auto previous = read_previous_run(path.string());
  std::filesystem::remove(path);
  ASSERT_TRUE(previous.has_value());
  EXPECT_EQ(previous->parent, s.parent);
  EXPECT_EQ(previous->starts, 2);
  EXPECT_EQ(previous->dds_lost.at("JointState"), 3u);
  EXPECT_EQ(previous->queue_dropped.at("JointState"), 4u);
  EXPECT_EQ(previous->dds_lost.at("SafetyState"), 5u);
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
