// The gateway's stop latch: only a reset it saw itself, then RUNNING, lifts a stop.
#include "mrac/gateway/safety_gate.hpp"

#include <gtest/gtest.h>

namespace mrac::gateway {
namespace {

using safety::Reason;
using safety::SafetyStateId;
using safety::StopCategory;

constexpr std::int64_t kMs = 1'000'000;

SafetyInput sample(SafetyStateId state, std::int64_t at_ns,
                   StopCategory category = StopCategory::kNone) {
  SafetyInput in;
  in.received_ns = at_ns;
  in.state = state;
  in.category = category;
  return in;
}

TEST(SafetyGate, HoldsUntilTheFirstSampleAndRunsOnRunning) {
  SafetyGate gate({});
  EXPECT_EQ(gate.step({}, 10 * kMs), Mode::kHold);
  EXPECT_EQ(gate.step(sample(SafetyStateId::kReady, 20 * kMs), 20 * kMs), Mode::kHold);
  EXPECT_EQ(gate.step(sample(SafetyStateId::kRunning, 30 * kMs), 30 * kMs), Mode::kRun);
  EXPECT_FALSE(gate.latched());
}

TEST(SafetyGate, ABareRunningAfterAStopIsIgnored) {
  SafetyGate gate({});
  gate.step(sample(SafetyStateId::kRunning, 1 * kMs), 1 * kMs);
  EXPECT_EQ(gate.step(sample(SafetyStateId::kStopped, 2 * kMs, StopCategory::kCat1), 2 * kMs),
            Mode::kStopCat1);
  // A spoofed or replayed RUNNING with no reset.
  EXPECT_EQ(gate.step(sample(SafetyStateId::kRunning, 3 * kMs), 3 * kMs), Mode::kStopCat1);
  EXPECT_TRUE(gate.latched());
}

TEST(SafetyGate, AResetThenRunningLiftsTheStop) {
  SafetyGate gate({});
  gate.step(sample(SafetyStateId::kFault, 1 * kMs, StopCategory::kCat0), 1 * kMs);
  auto in = sample(SafetyStateId::kFault, 5 * kMs, StopCategory::kCat0);
  in.reset_id = 77;
  in.reset_received_ns = 5 * kMs;
  EXPECT_EQ(gate.step(in, 5 * kMs), Mode::kStopCat0);
  in.state = SafetyStateId::kReady;
  in.received_ns = 6 * kMs;
  EXPECT_EQ(gate.step(in, 6 * kMs), Mode::kHold);
  in.state = SafetyStateId::kRunning;
  in.received_ns = 7 * kMs;
  EXPECT_EQ(gate.step(in, 7 * kMs), Mode::kRun);
  EXPECT_FALSE(gate.latched());
}

TEST(SafetyGate, ARunningReceivedBeforeTheResetDoesNotCount) {
  SafetyGate gate({});
  gate.step(sample(SafetyStateId::kStopped, 1 * kMs, StopCategory::kCat1), 1 * kMs);
  auto in = sample(SafetyStateId::kRunning, 4 * kMs);
  in.reset_id = 5;
  in.reset_received_ns = 5 * kMs;
  EXPECT_EQ(gate.step(in, 5 * kMs), Mode::kStopCat1);
  in.received_ns = 6 * kMs;
  EXPECT_EQ(gate.step(in, 6 * kMs), Mode::kRun);
}

TEST(SafetyGate, AResetExpiresWhenNoRunningFollows) {
  SafetyGate gate({.safety_timeout_ns = 10'000 * kMs, .reset_window_ns = 100 * kMs});
  gate.step(sample(SafetyStateId::kStopped, 1 * kMs, StopCategory::kCat1), 1 * kMs);
  auto in = sample(SafetyStateId::kStopped, 2 * kMs, StopCategory::kCat1);
  in.reset_id = 9;
  in.reset_received_ns = 2 * kMs;
  gate.step(in, 2 * kMs);
  in.state = SafetyStateId::kRunning;
  in.received_ns = 500 * kMs;
  EXPECT_EQ(gate.step(in, 500 * kMs), Mode::kStopCat1);
  // The same reset id again is not a new reset.
  EXPECT_EQ(gate.step(in, 501 * kMs), Mode::kStopCat1);
}

TEST(SafetyGate, SilenceIsAQuickStopThatStaysLatched) {
  SafetyGate gate({.safety_timeout_ns = 200 * kMs});
  gate.step(sample(SafetyStateId::kRunning, 1 * kMs), 1 * kMs);
  EXPECT_EQ(gate.step(sample(SafetyStateId::kRunning, 1 * kMs), 300 * kMs), Mode::kNoSafety);
  // A new supervisor says RUNNING at once: still latched, still the quick stop.
  EXPECT_EQ(gate.step(sample(SafetyStateId::kRunning, 400 * kMs), 400 * kMs), Mode::kNoSafety);
  // Its STOPPED keeps the quick stop (not the milder category 1).
  EXPECT_EQ(gate.step(sample(SafetyStateId::kStopped, 410 * kMs, StopCategory::kCat1), 410 * kMs),
            Mode::kNoSafety);
}

TEST(SafetyGate, AForeignSafetyStateIsAFaultUntilAReset) {
  SafetyGate gate({});
  auto in = sample(SafetyStateId::kRunning, 1 * kMs);
  gate.step(in, 1 * kMs);
  in.foreign_samples = 1;
  EXPECT_EQ(gate.step(in, 2 * kMs), Mode::kStopCat1);
  EXPECT_EQ(gate.fault_reason(), Reason::kForeignSafetyWriter);
  in.reset_id = 3;
  in.reset_received_ns = 3 * kMs;
  in.received_ns = 4 * kMs;
  EXPECT_EQ(gate.step(in, 4 * kMs), Mode::kRun);
  EXPECT_EQ(gate.fault_reason(), Reason::kNone);
}

TEST(SafetyGate, AnOwnFaultKeepsTheFirstCauseAndWinsOverRunning) {
  SafetyGate gate({});
  gate.step(sample(SafetyStateId::kRunning, 1 * kMs), 1 * kMs);
  gate.raise(Reason::kDriveParameter, 3);
  gate.raise(Reason::kSecondController, 2);
  EXPECT_EQ(gate.step(sample(SafetyStateId::kRunning, 2 * kMs), 2 * kMs), Mode::kStopCat1);
  EXPECT_EQ(gate.fault_reason(), Reason::kDriveParameter);
  EXPECT_EQ(gate.fault_joint(), 3);
}

TEST(SafetyGate, AFaultDuringACategory2StopIsACategory1Stop) {
  SafetyGate gate({});
  gate.step(sample(SafetyStateId::kStopping, 1 * kMs, StopCategory::kCat2), 1 * kMs);
  gate.raise(Reason::kAnotherMaster, 0);
  EXPECT_EQ(gate.step(sample(SafetyStateId::kStopping, 2 * kMs, StopCategory::kCat2), 2 * kMs),
            Mode::kStopCat1);
}

}  // namespace
}  // namespace mrac::gateway
