#include "joint_state_bridge.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace mrac::ros2_bridge {

JointStateBridge::JointStateBridge() = default;

void JointStateBridge::update(const msg::JointState& state) {
  const bool finite = std::isfinite(state.position_rad()) && std::isfinite(state.velocity_rad_s());
  if (state.joint_id() < 1 || state.joint_id() > kJointCount || !finite) {
    ++ignored_;
    return;
  }
  latest_[state.joint_id() - 1] = state;
}

std::optional<sensor_msgs::msg::dds_::JointState_> JointStateBridge::message() const {
  sensor_msgs::msg::dds_::JointState_ out;
  std::int64_t newest_ns = 0;
  for (int j = 0; j < kJointCount; ++j) {
    const auto& s = latest_[static_cast<std::size_t>(j)];
    if (!s) {
      return std::nullopt;
    }
    out.name().push_back("joint" + std::to_string(j + 1));
    out.position().push_back(s->position_rad());
    out.velocity().push_back(s->velocity_rad_s());
    newest_ns = std::max(newest_ns, s->stamp_ns());
  }
  out.header().stamp().sec(static_cast<std::int32_t>(newest_ns / 1'000'000'000));
  out.header().stamp().nanosec(static_cast<std::uint32_t>(newest_ns % 1'000'000'000));
  return out;
}

std::optional<mrac_msgs::msg::dds_::JointState_> JointStateBridge::joint(int joint_id) const {
  if (joint_id < 1 || joint_id > kJointCount || !latest_[static_cast<std::size_t>(joint_id - 1)]) {
    return std::nullopt;
  }
  const msg::JointState& s = *latest_[static_cast<std::size_t>(joint_id - 1)];
  mrac_msgs::msg::dds_::JointState_ out;
  out.joint_id(s.joint_id());
  out.seq(s.seq());
  out.stamp_ns(s.stamp_ns());
  out.sync_stamp_ns(s.sync_stamp_ns());
  out.position_rad(s.position_rad());
  out.velocity_rad_s(s.velocity_rad_s());
  out.applied_voltage_v(s.applied_voltage_v());
  out.current_a(s.current_a());
  out.position_counts(s.position_counts());
  out.velocity_counts_s(s.velocity_counts_s());
  out.statusword(s.statusword());
  out.drive_state(s.drive_state());
  out.flags(s.flags());
  return out;
}

msg::MotionRequest to_motion_request(const mrac_msgs::msg::dds_::MotionRequest_& request) {
  msg::MotionRequest out;
  out.request_id(request.request_id());
  out.stamp_ns(request.stamp_ns());
  out.kind(request.kind());
  out.reserved(request.reserved());
  out.goal_position_rad(request.goal_position_rad());
  out.sine_amplitude_rad(request.sine_amplitude_rad());
  out.sine_phase_rad(request.sine_phase_rad());
  out.sine_period_s(request.sine_period_s());
  out.duration_s(request.duration_s());
  out.velocity_scale(request.velocity_scale());
  return out;
}

}  // namespace mrac::ros2_bridge
