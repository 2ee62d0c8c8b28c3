#include "gap_counter.hpp"

#include <gtest/gtest.h>

namespace mrac::recorder {
namespace {

SampleIds sample(std::uint64_t writer, std::int64_t rtps, std::int64_t receive_ns,
                 std::uint32_t joint = 0) {
  SampleIds s;
  s.writer_id = writer;
  s.writer_sequence = rtps;
  s.joint_id = joint;
  s.receive_ns = receive_ns;
  return s;
}

SampleIds with_sequence(SampleIds s, std::uint64_t sequence) {
  s.has_sequence = true;
  s.sequence = sequence;
  return s;
}

TEST(GapCounter, ConsecutiveSamplesHaveNoGapAndTheFirstIsABaseline) {
  GapCounter gaps;
  for (std::int64_t rtps = 40; rtps < 50; ++rtps) {
    EXPECT_EQ(gaps.observe(sample(7, rtps, rtps * 10)), GapCounter::Verdict::kNew);
  }
  const auto t = gaps.totals();
  EXPECT_EQ(t.samples, 10u);
  EXPECT_EQ(t.missing, 0u);
  EXPECT_EQ(t.gaps, 0u);
  ASSERT_EQ(gaps.writers().size(), 1u);
  EXPECT_EQ(gaps.writers()[0].first_writer_sequence, 40);
  EXPECT_EQ(gaps.writers()[0].last_writer_sequence, 49);
}

TEST(GapCounter, AJumpOfNPlusOneIsAGapOfNWithItsReceiveTimeSpan) {
  GapCounter gaps;
  gaps.observe(sample(1, 1, 1000));
  gaps.observe(sample(1, 2, 2000));
  gaps.observe(sample(1, 203, 2'002'000));  // 200 missing, 2 ms later
  gaps.observe(sample(1, 204, 2'003'000));
  gaps.observe(sample(1, 210, 2'010'000));  // 5 missing
  const auto& w = gaps.writers().at(0);
  EXPECT_EQ(w.missing, 205u);
  EXPECT_EQ(w.gaps, 2u);
  EXPECT_EQ(w.samples, 5u);
  EXPECT_EQ(w.largest.missing, 200u);
  EXPECT_EQ(w.largest.after_writer_sequence, 2);
  EXPECT_EQ(w.largest.after_receive_ns, 2000);
  EXPECT_EQ(w.largest.span_ns, 2'000'000);
}

TEST(GapCounter, WritersAreCountedApart) {
  GapCounter gaps;
  gaps.observe(sample(1, 1, 0));
  gaps.observe(sample(2, 100, 0));
  gaps.observe(sample(1, 2, 0));
  gaps.observe(sample(2, 103, 0));
  gaps.observe(sample(1, 3, 0));
  ASSERT_EQ(gaps.writers().size(), 2u);
  EXPECT_EQ(gaps.writers()[0].missing, 0u);
  EXPECT_EQ(gaps.writers()[1].missing, 2u);
  EXPECT_EQ(gaps.totals().missing, 2u);
  EXPECT_EQ(gaps.totals().samples, 5u);
}

TEST(GapCounter, SeenTellsASampleAlreadyCountedWithoutCountingIt) {
  GapCounter gaps;
  EXPECT_FALSE(gaps.seen(sample(1, 1, 0)));  // an unknown writer
  gaps.observe(sample(1, 1, 0));
  EXPECT_TRUE(gaps.seen(sample(1, 1, 0)));  // the same sample through the second reader
  EXPECT_FALSE(gaps.seen(sample(1, 2, 0)));
  EXPECT_FALSE(gaps.seen(sample(2, 1, 0)));  // another writer's first
  EXPECT_EQ(gaps.writers()[0].duplicates, 0u);
  EXPECT_EQ(gaps.totals().samples, 1u);
}

TEST(GapCounter, ASampleAtOrBelowTheLastSequenceNumberIsADuplicate) {
  GapCounter gaps;
  gaps.observe(sample(1, 5, 0));
  gaps.observe(sample(1, 6, 0));
  EXPECT_EQ(gaps.observe(sample(1, 6, 0)), GapCounter::Verdict::kDuplicate);
  EXPECT_EQ(gaps.observe(sample(1, 4, 0)), GapCounter::Verdict::kDuplicate);
  EXPECT_EQ(gaps.observe(sample(1, 7, 0)), GapCounter::Verdict::kNew);
  EXPECT_EQ(gaps.writers()[0].duplicates, 2u);
  EXPECT_EQ(gaps.writers()[0].samples, 3u);
  EXPECT_EQ(gaps.totals().missing, 0u);
}

TEST(GapCounter, TheTopicsOwnSequenceIsCountedPerJointOfAWriter) {
  // One writer for two joints (as tools_topic_pub does): the RTPS numbers interleave, the
  // per-joint seq must not.
  GapCounter gaps;
  std::int64_t rtps = 1;
  for (std::uint64_t seq = 1; seq <= 5; ++seq) {
    if (seq == 3) {
      gaps.observe(with_sequence(sample(9, rtps++, 0, 1), seq));  // joint 2 skipped seq 3
      continue;
    }
    gaps.observe(with_sequence(sample(9, rtps++, 0, 1), seq));
    gaps.observe(with_sequence(sample(9, rtps++, 0, 2), seq));
  }
  EXPECT_EQ(gaps.writers()[0].missing, 0u) << "every sample the writer wrote arrived";
  EXPECT_EQ(gaps.writers()[0].sequence_missing, 1u) << "joint 2's seq 3 was never written";
}

TEST(GapCounter, TheGapAfterTheRowsOfAnEarlierRunIsAcrossTheRestart) {
  GapCounter gaps;
  gaps.observe(sample(1, 1, 0), true);
  gaps.observe(sample(1, 2, 0), true);
  gaps.observe(sample(1, 4, 0), true);  // a gap inside the earlier run
  gaps.observe(sample(1, 150, 0));      // the first live sample: 145 missed over the restart
  gaps.observe(sample(1, 152, 0));
  const auto& w = gaps.writers()[0];
  EXPECT_EQ(w.missing, 1u + 145u + 1u);
  EXPECT_EQ(w.missing_across_restart, 145u);
  EXPECT_EQ(w.gaps, 3u);
  EXPECT_EQ(gaps.totals().missing_across_restart, 145u);
}

TEST(GapCounter, ARestoredWriterGetsItsParticipantFromTheSummaryAndKeepsALiveOne) {
  GapCounter gaps;
  gaps.observe(sample(1, 1, 0), true);
  gaps.set_participant(1, 42);
  gaps.set_participant(2, 43);  // unknown writer: ignored
  EXPECT_EQ(gaps.writers()[0].participant, 42u);
  auto live = sample(1, 2, 0);
  live.participant = 44;
  gaps.observe(live);
  EXPECT_EQ(gaps.writers()[0].participant, 44u);
  EXPECT_EQ(gaps.writers().size(), 1u);
}

}  // namespace
}  // namespace mrac::recorder
