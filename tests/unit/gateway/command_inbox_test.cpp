// CommandInbox ownership (docs/safety.md, hot standby): a joint's primary and its configured backup may hand the
// joint over to each other (DDS EXCLUSIVE ownership decides who is delivered); a second writer
// of one role while its owner is alive is still a second controller (FAULT 17).
#include "command_inbox.hpp"

#include <gtest/gtest.h>

namespace mrac::gateway {
namespace {

constexpr std::uint64_t kPrimaryWriter = 11;
constexpr std::uint64_t kBackupWriter = 22;
constexpr std::uint64_t kImpostorWriter = 33;
constexpr std::int64_t kMs = 1'000'000;

TEST(CommandInbox, TheBackupTakesOverFromALivePrimaryWithoutAFault) {
  CommandInbox inbox;
  inbox.open_cycle(1);
  ASSERT_EQ(inbox.offer(2, 1, 0.5, kPrimaryWriter, CommandSource::kPrimary, 10 * kMs),
            CommandVerdict::kAccepted);
  inbox.open_cycle(2);

  const auto verdict = inbox.offer(2, 2, 0.6, kBackupWriter, CommandSource::kBackup, 20 * kMs);

  EXPECT_EQ(verdict, CommandVerdict::kAccepted);
  EXPECT_FALSE(inbox.take_second_controller(1));
  const OwnerReport report = inbox.owner_report(1);
  EXPECT_EQ(report.active, 2);
  EXPECT_EQ(report.switches, 1U);
  EXPECT_EQ(report.last_switch_ns, 20 * kMs);
  std::int16_t mv = 0;
  ASSERT_TRUE(inbox.take(1, 2, mv));
  EXPECT_EQ(mv, 600);
}

TEST(CommandInbox, ThePrimaryTakesItsJointBackAndEachHandOverIsCounted) {
  CommandInbox inbox;
  inbox.open_cycle(1);
  inbox.offer(1, 1, 0.1, kPrimaryWriter, CommandSource::kPrimary, 10 * kMs);
  inbox.offer(1, 1, 0.1, kBackupWriter, CommandSource::kBackup, 11 * kMs);

  const auto verdict = inbox.offer(1, 1, 0.1, kPrimaryWriter, CommandSource::kPrimary, 12 * kMs);

  EXPECT_EQ(verdict, CommandVerdict::kAccepted);
  EXPECT_EQ(inbox.owner_report(0).active, 1);
  EXPECT_EQ(inbox.owner_report(0).switches, 2U);
  EXPECT_FALSE(inbox.take_second_controller(0));
}

TEST(CommandInbox, ASecondWriterOfTheBackupRoleIsASecondController) {
  CommandInbox inbox;
  inbox.open_cycle(1);
  inbox.offer(3, 1, 0.1, kPrimaryWriter, CommandSource::kPrimary, 10 * kMs);
  inbox.offer(3, 1, 0.1, kBackupWriter, CommandSource::kBackup, 11 * kMs);

  const auto verdict = inbox.offer(3, 1, 0.1, kImpostorWriter, CommandSource::kBackup, 12 * kMs);

  EXPECT_EQ(verdict, CommandVerdict::kNotOwner);
  EXPECT_TRUE(inbox.take_second_controller(2));
  EXPECT_EQ(inbox.owner_report(2).switches, 1U);
}

TEST(CommandInbox, ASecondPrimaryWriterIsStillASecondController) {
  CommandInbox inbox;
  inbox.open_cycle(1);
  inbox.offer(4, 1, 0.1, kPrimaryWriter, true, 10 * kMs);

  const auto verdict = inbox.offer(4, 1, 0.1, kImpostorWriter, true, 11 * kMs);

  EXPECT_EQ(verdict, CommandVerdict::kNotOwner);
  EXPECT_TRUE(inbox.take_second_controller(3));
  EXPECT_EQ(inbox.owner_report(3).active, 1);
  EXPECT_EQ(inbox.owner_report(3).switches, 0U);
}

TEST(CommandInbox, AStrangerNeitherCommandsNorSwitches) {
  CommandInbox inbox;
  inbox.open_cycle(1);

  const auto verdict = inbox.offer(2, 1, 4.9, kImpostorWriter, CommandSource::kForeign, kMs);

  EXPECT_EQ(verdict, CommandVerdict::kForeign);
  EXPECT_EQ(inbox.owner_report(1).active, 0);
  EXPECT_EQ(inbox.counters(1).foreign, 1U);
}

// The cycle thread sleeps until the cycle's commands are all in: one wake-up per cycle, not
// one per joint (docs/performance.md). A rejected or past command wakes nobody.
TEST(CommandInbox, OnlyTheCommandThatCompletesTheCycleWakesTheCycleThread) {
  CommandInbox inbox;
  inbox.open_cycle(7);
  const std::uint32_t before = inbox.signal().count();

  for (std::uint32_t joint = 1; joint < CommandInbox::kJoints; ++joint) {
    ASSERT_EQ(inbox.offer(joint, 7, 0.1, 100 + joint, CommandSource::kPrimary, kMs),
              CommandVerdict::kAccepted);
  }
  inbox.offer(4, 6, 0.1, 104, CommandSource::kPrimary, kMs);  // past cycle
  inbox.offer(4, 7, 9.0, 104, CommandSource::kPrimary, kMs);  // out of range
  EXPECT_EQ(inbox.signal().count(), before);
  EXPECT_FALSE(inbox.complete(7));

  ASSERT_EQ(inbox.offer(4, 7, 0.1, 104, CommandSource::kPrimary, kMs), CommandVerdict::kAccepted);

  EXPECT_TRUE(inbox.complete(7));
  EXPECT_EQ(inbox.signal().count(), before + 1);
  EXPECT_TRUE(inbox.signal().wait_for(before, 0));
}

}  // namespace
}  // namespace mrac::gateway
