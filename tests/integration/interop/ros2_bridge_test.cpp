// mrac-ros2-bridge's core (services/ros2_bridge/joint_state_bridge.hpp): four JointState
// samples become one sensor_msgs/JointState; bad samples are ignored and counted.
#include <gtest/gtest.h>

#include <cmath>

#include "joint_state_bridge.hpp"

namespace mrac::ros2_bridge {
namespace {

msg::JointState state(std::uint32_t joint_id, double position_rad, std::int64_t stamp_ns) {
  msg::JointState s;
  s.joint_id(joint_id);
  s.seq(7);
  s.stamp_ns(stamp_ns);
  s.position_rad(position_rad);
  s.velocity_rad_s(0.5 * position_rad);
  return s;
}

TEST(Ros2Bridge, AMessageOnlyOnceEveryJointHasASampleNamedAndInJointOrder) {
  JointStateBridge bridge;
  for (std::uint32_t j : {3U, 1U, 4U}) {
    bridge.update(state(j, 0.1 * j, 1'000'000'000LL * j));
  }
  EXPECT_FALSE(bridge.message().has_value()) << "joint 2 has not sent yet";
  bridge.update(state(2, 0.2, 2'500'000'001LL));
  const auto m = bridge.message();
  ASSERT_TRUE(m.has_value());
  ASSERT_EQ(m->name().size(), 4U);
  for (std::size_t j = 0; j < 4; ++j) {
    EXPECT_EQ(m->name()[j], "joint" + std::to_string(j + 1));
    EXPECT_DOUBLE_EQ(m->position()[j], 0.1 * static_cast<double>(j + 1));
    EXPECT_DOUBLE_EQ(m->velocity()[j], 0.05 * static_cast<double>(j + 1));
  }
  EXPECT_TRUE(m->effort().empty());
  EXPECT_EQ(m->header().stamp().sec(), 4) << "the newest stamp: joint 4's, 4 s";
  EXPECT_EQ(m->header().stamp().nanosec(), 0U);
  const auto joint2 = bridge.joint(2);
  ASSERT_TRUE(joint2.has_value());
  EXPECT_EQ(joint2->joint_id(), 2U);
  EXPECT_EQ(joint2->stamp_ns(), 2'500'000'001LL);
  EXPECT_FALSE(bridge.joint(5).has_value());
}

TEST(Ros2Bridge, BadJointIdsAndNonFiniteValuesAreIgnoredAndCounted) {
  JointStateBridge bridge;
  bridge.update(state(0, 0.1, 1));
  bridge.update(state(5, 0.1, 1));
  bridge.update(state(1, NAN, 1));
  bridge.update(state(2, INFINITY, 1));
  EXPECT_EQ(bridge.ignored(), 4U);
  EXPECT_FALSE(bridge.joint(1).has_value());
  EXPECT_FALSE(bridge.message().has_value());
}

TEST(Ros2Bridge, AMotionRequestIsForwardedFieldForField) {
  mrac_msgs::msg::dds_::MotionRequest_ r;
  r.request_id(42);
  r.stamp_ns(123);
  r.kind(2);
  r.goal_position_rad({0.1, -0.2, 0.3, -0.4});
  r.sine_amplitude_rad({1, 2, 3, 4});
  r.sine_phase_rad({5, 6, 7, 8});
  r.sine_period_s(10);
  r.duration_s(11);
  r.velocity_scale(0.5);
  const msg::MotionRequest out = to_motion_request(r);
  EXPECT_EQ(out.request_id(), 42U);
  EXPECT_EQ(out.stamp_ns(), 123);
  EXPECT_EQ(out.kind(), 2);
  EXPECT_EQ(out.goal_position_rad(), r.goal_position_rad());
  EXPECT_EQ(out.sine_amplitude_rad(), r.sine_amplitude_rad());
  EXPECT_EQ(out.sine_phase_rad(), r.sine_phase_rad());
  EXPECT_DOUBLE_EQ(out.sine_period_s(), 10);
  EXPECT_DOUBLE_EQ(out.duration_s(), 11);
  EXPECT_DOUBLE_EQ(out.velocity_scale(), 0.5);
}

}  // namespace
}  // namespace mrac::ros2_bridge
