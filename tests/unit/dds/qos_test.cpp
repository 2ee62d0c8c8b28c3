#include "mrac/dds/qos.hpp"

#include <gtest/gtest.h>

namespace mrac::dds {
namespace {

using namespace std::chrono_literals;

TEST(Qos, LoopQosAt100HzUsesThreePeriodsAndTwentyMsLeaseFloor) {
  const auto qos = loop_qos(10ms);
  EXPECT_EQ(qos.preset, QosPreset::kLoop);
  EXPECT_EQ(qos.deadline, 30ms);
  EXPECT_EQ(qos.liveliness_lease, 50ms);
}

TEST(Qos, LoopQosAt1kHzKeepsDeadlineAboveTimerResolution) {
  const auto qos = loop_qos(1ms);
  EXPECT_EQ(qos.deadline, 3ms);
  EXPECT_EQ(qos.liveliness_lease, 20ms);
}

TEST(Qos, ApplySetsDeadlineAndLease) {
  eprosima::fastdds::dds::DataReaderQos reader;
  TopicQos qos{QosPreset::kLoop, 30ms, 50ms, {}};
  apply(qos, reader);
  EXPECT_EQ(reader.deadline().period.seconds, 0);
  EXPECT_EQ(reader.deadline().period.nanosec, 30'000'000u);
  EXPECT_EQ(reader.liveliness().lease_duration.nanosec, 50'000'000u);
}

TEST(Qos, JointCommandLeaseIsOnePeriodWithAFiveMsFloor) {
  const auto at_100_hz = joint_command_qos(10ms, kBackupStrength);
  EXPECT_EQ(at_100_hz.preset, QosPreset::kLoop);
  EXPECT_EQ(at_100_hz.deadline, 30ms);
  EXPECT_EQ(at_100_hz.liveliness_lease, 10ms);
  EXPECT_EQ(at_100_hz.ownership_strength, kBackupStrength);
  EXPECT_EQ(joint_command_qos(1ms, kPrimaryStrength).liveliness_lease, 5ms);
  EXPECT_GT(kPrimaryStrength, kBackupStrength);
}

TEST(Qos, WatchQosHasNoDeadlineAndNoLease) {
  const auto qos = watch_qos();
  EXPECT_EQ(qos.preset, QosPreset::kLoop);
  EXPECT_EQ(qos.deadline, 0ns);
  EXPECT_EQ(qos.liveliness_lease, 0ns);
}

TEST(Qos, JointStateReaderQosKeepsTheDeadlineAndDropsTheLease) {
  const auto qos = joint_state_reader_qos(10ms);
  EXPECT_EQ(qos.deadline, loop_qos(10ms).deadline);
  EXPECT_EQ(qos.liveliness_lease, 0ns);
}

TEST(Qos, JointCommandWatchQosKeepsTheLeaseForTheStandbyHandOverButNoDeadline) {
  const auto qos = joint_command_watch_qos(10ms);
  EXPECT_EQ(qos.deadline, 0ns);
  EXPECT_EQ(qos.liveliness_lease, loop_qos(10ms).liveliness_lease);
  EXPECT_GE(qos.liveliness_lease, joint_command_qos(10ms, kPrimaryStrength).liveliness_lease);
}

TEST(Qos, ExclusiveOwnershipSetsKindAndTheWritersStrength) {
  eprosima::fastdds::dds::DataWriterQos writer;
  eprosima::fastdds::dds::DataReaderQos reader;
  apply_exclusive_ownership(joint_command_qos(10ms, kPrimaryStrength), writer);
  apply_exclusive_ownership(reader);
  EXPECT_EQ(writer.ownership().kind, eprosima::fastdds::dds::EXCLUSIVE_OWNERSHIP_QOS);
  EXPECT_EQ(writer.ownership_strength().value, kPrimaryStrength);
  EXPECT_EQ(reader.ownership().kind, eprosima::fastdds::dds::EXCLUSIVE_OWNERSHIP_QOS);
}

TEST(Qos, PresetNamesMatchProfileNames) {
  EXPECT_STREQ(preset_name(QosPreset::kLoop), "loop");
  EXPECT_STREQ(preset_name(QosPreset::kState), "state");
  EXPECT_STREQ(preset_name(QosPreset::kCommand), "command");
  EXPECT_STREQ(preset_name(QosPreset::kStatus), "status");
  EXPECT_STREQ(preset_name(QosPreset::kRequest), "request");
  EXPECT_STREQ(preset_name(QosPreset::kRecordState), "record_state");
}

}  // namespace
}  // namespace mrac::dds
