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

}  // namespace mrac::ros2_bridge
