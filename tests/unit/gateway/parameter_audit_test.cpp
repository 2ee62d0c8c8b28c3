// The parameter audit against a simulated drive's object dictionary.
#include "mrac/gateway/parameter_audit.hpp"

#include <gtest/gtest.h>

#include "mrac/drive_sim/simulated_drive.hpp"

namespace mrac::gateway {
namespace {

constexpr std::int64_t kMs = 1'000'000;

struct Bench {
  Bench() : drive(drive::SimulatedDrive::create({.node_id = 2}).value()) {
    drive.tick(0);  // boots
    drive.clear_tx_frames();
  }
  /// The drive's SDO response to `request`, if any.
  std::optional<drive::CanFrame> answer(const drive::CanFrame& request, std::int64_t now_ns) {
    drive.handle(request, now_ns);
    std::optional<drive::CanFrame> response;
    for (const auto& frame : drive.tx_frames()) {
      if (frame.id == drive::kSdoResponseBase + 2) {
        response = frame;
      }
    }
    drive.clear_tx_frames();
    return response;
  }
  /// Sends the audit's request to the drive and returns the drive's answer, if any.
  std::optional<drive::CanFrame> exchange(ParameterAudit& audit, std::int64_t now_ns) {
    const auto request = audit.next_request(now_ns);
    if (!request) {
      return std::nullopt;
    }
    return answer(*request, now_ns);
  }
  drive::SimulatedDrive drive;
};

TEST(ParameterAudit, MatchesWhatTheDriveHoldsRoundRobin) {
  Bench bench;
  ParameterAudit audit(10 * kMs, 100 * kMs);
  ASSERT_TRUE(audit.add({2, 0x6007, 0, 3}));  // quick stop on connection loss (power-up value)
  ASSERT_TRUE(audit.add({2, 0x1018, 1, drive::kSimVendorId}));
  for (int i = 0; i < 4; ++i) {
    const auto answer = bench.exchange(audit, i * 10 * kMs);
    ASSERT_TRUE(answer) << "read " << i;
    EXPECT_EQ(audit.on_response(*answer).event, AuditEvent::kMatched);
  }
  EXPECT_EQ(audit.reads_matched(), 4U);
  EXPECT_EQ(audit.rounds(), 2U);
}

TEST(ParameterAudit, AChangedParameterIsAMismatchWithTheValueRead) {
  Bench bench;
  drive::SdoClient writer(2, 100 * kMs);
  const auto write = writer.write(0x6007, 0, 0, 2, 0);  // "no action" on connection loss
  ASSERT_TRUE(write);
  const auto written = bench.answer(*write, 0);
  ASSERT_TRUE(written);
  writer.handle(*written);
  ASSERT_EQ(writer.status(), drive::SdoClientStatus::kDone);
  ParameterAudit audit(10 * kMs, 100 * kMs);
  audit.add({2, 0x6007, 0, 3});
  const auto answer = bench.exchange(audit, 0);
  ASSERT_TRUE(answer);
  const AuditFinding finding = audit.on_response(*answer);
  EXPECT_EQ(finding.event, AuditEvent::kMismatch);
  EXPECT_EQ(finding.value, 0U);
  EXPECT_EQ(finding.entry.index, 0x6007);
}

TEST(ParameterAudit, AMissingObjectIsAMismatch) {
  Bench bench;
  ParameterAudit audit(10 * kMs, 100 * kMs);
  audit.add({2, 0x1A05, 0, 2});
  const auto answer = bench.exchange(audit, 0);
  ASSERT_TRUE(answer);
  EXPECT_EQ(audit.on_response(*answer).event, AuditEvent::kMismatch);
}

TEST(ParameterAudit, ReadsAreSpacedAndOneAtATime) {
  ParameterAudit audit(50 * kMs, 20 * kMs);
  audit.add({1, 0x1017, 0, 100});
  audit.add({1, 0x605A, 0, 2});
  ASSERT_TRUE(audit.next_request(0));
  EXPECT_FALSE(audit.next_request(60 * kMs)) << "the first read is still pending";
}

TEST(ParameterAudit, ThreeUnansweredReadsInARowAreNoAnswer) {
  ParameterAudit audit(10 * kMs, 20 * kMs);
  audit.add({4, 0x1017, 0, 100});
  std::int64_t now = 0;
  AuditFinding finding;
  for (int attempt = 0; attempt < ParameterAudit::kMaxMisses; ++attempt) {
    ASSERT_TRUE(audit.next_request(now)) << "attempt " << attempt;
    now += 30 * kMs;
    finding = audit.tick(now);
  }
  EXPECT_EQ(finding.event, AuditEvent::kNoAnswer);
  EXPECT_EQ(finding.entry.node_id, 4);
}

TEST(ParameterAudit, TheDriveServesItsMappingObjectsAsTheTableSays) {
  Bench bench;
  ParameterAudit audit(1 * kMs, 100 * kMs);
  for (const auto& object : drive::pdo_mapping_objects(drive::Mapping::kDefault)) {
    audit.add({2, object.index, 0, object.count});
    for (std::uint8_t e = 0; e < object.count; ++e) {
      audit.add({2, object.index, static_cast<std::uint8_t>(e + 1), object.entries[e]});
    }
  }
  const auto entries = audit.size();
  for (std::size_t i = 0; i < entries; ++i) {
    const auto answer = bench.exchange(audit, static_cast<std::int64_t>(i) * kMs);
    ASSERT_TRUE(answer);
    EXPECT_EQ(audit.on_response(*answer).event, AuditEvent::kMatched) << "entry " << i;
  }
}

}  // namespace
}  // namespace mrac::gateway
