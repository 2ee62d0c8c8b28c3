#pragma once
/// mrac-ros2-bridge's core: our four JointState samples (keyed, one per joint) become one ROS 2
/// sensor_msgs/msg/JointState (unkeyed, joints named joint1..joint4, positions in rad).
#include <mrac_msgs/JointState.h>
#include <mrac_msgs/MotionRequest.h>
#include <mrac_msgs/mrac_msgs_dds.h>
#include <mrac_msgs/sensor_msgs_JointState.h>

#include <array>
#include <cstdint>
#include <optional>

#include "mrac/msg/wire.hpp"

namespace mrac::ros2_bridge {

inline constexpr int kJointCount = wire::kJointCount;

class JointStateBridge {
 public:
  JointStateBridge();
  /// The latest sample of its joint; a joint_id outside 1-4 or a non-finite value is ignored
  /// (counted). Called from the DDS listener thread, under the caller's lock.
  void update(const msg::JointState& state);
  /// The ROS 2 message of the latest samples, once every joint has sent one; stamp: the
  /// newest sample's stamp_ns.
  std::optional<sensor_msgs::msg::dds_::JointState_> message() const;
  /// Joint `joint_id`'s latest sample as mrac_msgs/JointState (nullopt before the first).
  std::optional<mrac_msgs::msg::dds_::JointState_> joint(int joint_id) const;
  std::uint64_t ignored() const { return ignored_; }

 private:
  std::array<std::optional<msg::JointState>, kJointCount> latest_;
  std::uint64_t ignored_ = 0;
};

/// mrac_msgs/MotionRequest (rt/mrac/motion_request) as our MotionRequest, field for field.
msg::MotionRequest to_motion_request(const mrac_msgs::msg::dds_::MotionRequest_& request);

}  // namespace mrac::ros2_bridge
