// Every check a joint controller applies to its JointState and JointSetpoint inputs.
#include "input_checks.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace mrac::joint {
namespace {

constexpr std::int64_t kNow = 1'000'000'000'000;
constexpr std::int64_t kMs = 1'000'000;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

InputChecks checks(std::uint64_t setpoint_window = 1) {
  return InputChecks({.joint_id = 2,
                      .min_position_rad = -1.0,
                      .max_position_rad = 1.0,
                      .max_setpoint_velocity_rad_s = 2.0,
                      .max_sample_age_ns = 500 * kMs,
                      .setpoint_window = setpoint_window});
}

StateSample state(std::uint64_t seq) { return {2, seq, kNow, 0.1, 0.0}; }
SetpointSample setpoint(std::uint64_t seq) { return {2, seq, kNow, 0.1, 0.0, 0.0}; }

TEST(InputChecks, AGoodStateAndSetpointAreAccepted) {
  auto c = checks();
  EXPECT_EQ(c.check_state(state(1), 7, kNow), Verdict::kAccept);
  EXPECT_EQ(c.check_setpoint(setpoint(1), 8, kNow), Verdict::kAccept);
}

TEST(InputChecks, JointIds) {
  auto c = checks();
  auto s = state(1);
  s.joint_id = 3;
  EXPECT_EQ(c.check_state(s, 7, kNow), Verdict::kOtherJoint);
  s.joint_id = 0;
  EXPECT_EQ(c.check_state(s, 7, kNow), Verdict::kWrongJoint);
  auto p = setpoint(1);
  p.joint_id = 9;
  EXPECT_EQ(c.check_setpoint(p, 7, kNow), Verdict::kWrongJoint);
}

TEST(InputChecks, NonFiniteValues) {
  auto c = checks();
  auto s = state(1);
  s.velocity_rad_s = kNan;
  EXPECT_EQ(c.check_state(s, 7, kNow), Verdict::kNonFinite);
  auto p = setpoint(1);
  p.acceleration_rad_s2 = std::numeric_limits<double>::infinity();
  EXPECT_EQ(c.check_setpoint(p, 7, kNow), Verdict::kNonFinite);
}

TEST(InputChecks, SetpointsOutsideTheLimits) {
  auto c = checks();
  auto p = setpoint(1);
  p.position_rad = 1.5;
  EXPECT_EQ(c.check_setpoint(p, 7, kNow), Verdict::kOutOfLimits);
  p.position_rad = 0.0;
  p.velocity_rad_s = -2.5;
  EXPECT_EQ(c.check_setpoint(p, 7, kNow), Verdict::kOutOfLimits);
}

TEST(InputChecks, StaleAndFutureStamps) {
  auto c = checks();
  auto s = state(1);
  s.stamp_ns = kNow - 600 * kMs;
  EXPECT_EQ(c.check_state(s, 7, kNow), Verdict::kStampTooOld);
  s.stamp_ns = kNow + 600 * kMs;
  EXPECT_EQ(c.check_state(s, 7, kNow), Verdict::kStampAhead);
  auto p = setpoint(1);
  p.stamp_ns = kNow - 600 * kMs;
  EXPECT_EQ(c.check_setpoint(p, 7, kNow), Verdict::kStampTooOld);
}

TEST(InputChecks, DuplicateAndBackwardsSeqPerWriter) {
  auto c = checks();
  EXPECT_EQ(c.check_state(state(5), 7, kNow), Verdict::kAccept);
  EXPECT_EQ(c.check_state(state(5), 7, kNow), Verdict::kDuplicate);
  EXPECT_EQ(c.check_state(state(4), 7, kNow), Verdict::kBackwards);
  EXPECT_EQ(c.check_state(state(2), 8, kNow), Verdict::kAccept) << "a new writer starts anew";
  EXPECT_EQ(c.check_setpoint(setpoint(3), 7, kNow), Verdict::kAccept);
  EXPECT_EQ(c.check_setpoint(setpoint(3), 7, kNow), Verdict::kDuplicate);
  EXPECT_EQ(c.check_setpoint(setpoint(2), 7, kNow), Verdict::kBackwards) << "real time: window 1";
}

TEST(InputChecks, AMissedOlderSetpointIsAcceptedOnceWithinTheWindow) {
  // Lock-step: the planner re-publishes setpoints k and k+1 when the gateway re-sends
  // JointState k: a controller that has k+1 but missed k takes k then, and each only once.
  auto c = checks(SequenceWindow::kMaxWindow);
  EXPECT_EQ(c.check_setpoint(setpoint(11), 7, kNow), Verdict::kAccept);
  EXPECT_EQ(c.check_setpoint(setpoint(10), 7, kNow), Verdict::kAccept) << "missed, now filled";
  EXPECT_EQ(c.check_setpoint(setpoint(10), 7, kNow), Verdict::kDuplicate);
  EXPECT_EQ(c.check_setpoint(setpoint(11), 7, kNow), Verdict::kDuplicate);
  EXPECT_EQ(c.check_setpoint(setpoint(12), 7, kNow), Verdict::kAccept);
  EXPECT_EQ(c.check_setpoint(setpoint(10), 7, kNow), Verdict::kDuplicate) << "still remembered";
}

TEST(InputChecks, ASetpointOlderThanTheWindowIsBackwards) {
  constexpr std::uint64_t kWindow = SequenceWindow::kMaxWindow;
  auto c = checks(kWindow);
  EXPECT_EQ(c.check_setpoint(setpoint(100), 7, kNow), Verdict::kAccept);
  EXPECT_EQ(c.check_setpoint(setpoint(100 - kWindow + 1), 7, kNow), Verdict::kAccept);
  EXPECT_EQ(c.check_setpoint(setpoint(100 - kWindow), 7, kNow), Verdict::kBackwards);
  // A jump ahead by more than the window forgets what was seen below it.
  EXPECT_EQ(c.check_setpoint(setpoint(100 + 2 * kWindow), 7, kNow), Verdict::kAccept);
  EXPECT_EQ(c.check_setpoint(setpoint(100 + kWindow + 1), 7, kNow), Verdict::kAccept);
  EXPECT_EQ(c.check_setpoint(setpoint(100 + kWindow), 7, kNow), Verdict::kBackwards);
  EXPECT_EQ(c.check_setpoint(setpoint(5), 8, kNow), Verdict::kAccept) << "a new writer starts anew";
}

TEST(InputChecks, ARejectedSampleDoesNotAdvanceTheSequence) {
  auto c = checks();
  EXPECT_EQ(c.check_state(state(5), 7, kNow), Verdict::kAccept);
  auto bad = state(9);
  bad.position_rad = kNan;
  EXPECT_EQ(c.check_state(bad, 7, kNow), Verdict::kNonFinite);
  EXPECT_EQ(c.check_state(state(6), 7, kNow), Verdict::kAccept);
}

}  // namespace
}  // namespace mrac::joint
