// mrac-ros2-bridge: republishes our JointState under ROS 2's conventions (docs/operations.md),
// unkeyed, at --rate-hz: as sensor_msgs/msg/JointState on rt/joint_states (rviz, PlotJuggler,
// `ros2 topic echo /joint_states` with no package of ours) and as mrac_msgs/msg/JointState on
// rt/mrac/joint_states, one per joint (idl/ros2/mrac_msgs). It forwards mrac_msgs/MotionRequest
// from rt/mrac/motion_request to MotionRequest.
#include <mrac_msgs/mrac_msgs_ddsPubSubTypes.h>
#include <mrac_msgs/sensor_msgs_JointStatePubSubTypes.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <array>
#include <chrono>
#include <mutex>
#include <thread>

#include "joint_state_bridge.hpp"
#include "mrac/dds/publisher.hpp"
#include "mrac/dds/subscriber.hpp"
#include "mrac/service/cli_checks.hpp"
#include "mrac/service/dds_setup.hpp"
#include "mrac/service/run_main.hpp"
#include "mrac/service/signals.hpp"

namespace mrac::dds {
template <>
struct TopicTraits<sensor_msgs::msg::dds_::JointState_> {
  using PubSubType = sensor_msgs::msg::dds_::JointState_PubSubType;
  static constexpr const char* kName = "rt/joint_states";  // ROS 2's /joint_states
  static constexpr bool kExclusiveOwnership = false;
};
template <>
struct TopicTraits<mrac_msgs::msg::dds_::JointState_> {
  using PubSubType = mrac_msgs::msg::dds_::JointState_PubSubType;
  static constexpr const char* kName = "rt/mrac/joint_states";
  static constexpr bool kExclusiveOwnership = false;
};
template <>
struct TopicTraits<mrac_msgs::msg::dds_::MotionRequest_> {
  using PubSubType = mrac_msgs::msg::dds_::MotionRequest_PubSubType;
  static constexpr const char* kName = "rt/mrac/motion_request";
  static constexpr bool kExclusiveOwnership = false;
};
}  // namespace mrac::dds

namespace {

mrac::service::Outcome run(mrac::service::Main& main) {
  double rate_hz = 50.0;
  main.app.add_option("--rate-hz", rate_hz, "Publish rate of rt/joint_states, Hz (50)")
      ->check(mrac::service::finite_range(1.0, 1000.0));
  if (const auto code = main.start()) {
    return *code;
  }
  auto participant = mrac::service::make_participant(main.common, "mrac-ros2-bridge");
  if (!participant) {
    return mrac::service::failure(participant.error());
  }
  std::mutex mutex;
  mrac::ros2_bridge::JointStateBridge bridge;
  mrac::dds::SubscriberCallbacks<mrac::msg::JointState> callbacks;
  callbacks.on_sample = [&](const mrac::msg::JointState& s, const mrac::dds::SampleMeta&) {
    std::lock_guard lock(mutex);
    bridge.update(s);
  };
  auto states = mrac::dds::Subscriber<mrac::msg::JointState>::create(
      **participant, {mrac::dds::QosPreset::kStatus, {}, {}, {}}, callbacks);
  // Reliable and volatile readers (rviz, robot_state_publisher) and best-effort ones
  // (PlotJuggler, sensor-data QoS) both match a reliable writer; KEEP_LAST 1 never blocks.
  auto out = mrac::dds::Publisher<sensor_msgs::msg::dds_::JointState_>::create(
      **participant, {mrac::dds::QosPreset::kCommand, {}, {}, {}});
  auto joints = mrac::dds::Publisher<mrac_msgs::msg::dds_::JointState_>::create(
      **participant, {mrac::dds::QosPreset::kCommand, {}, {}, {}});
  // A ROS 2-named move request, forwarded to the planner's MotionRequest.
  auto requests = mrac::dds::Publisher<mrac::msg::MotionRequest>::create(
      **participant, {mrac::dds::QosPreset::kCommand, {}, {}, {}});
  if (!states || !out || !joints || !requests) {
    return mrac::service::failure(!states   ? states.error()
                                  : !out    ? out.error()
                                  : !joints ? joints.error()
                                            : requests.error());
  }
  mrac::dds::SubscriberCallbacks<mrac_msgs::msg::dds_::MotionRequest_> on_request;
  on_request.on_sample = [&requests](const mrac_msgs::msg::dds_::MotionRequest_& r,
                                     const mrac::dds::SampleMeta&) {
    spdlog::info("forwarding rt/mrac/motion_request {} to MotionRequest", r.request_id());
    (*requests)->write(mrac::ros2_bridge::to_motion_request(r));
  };
  auto ros_requests = mrac::dds::Subscriber<mrac_msgs::msg::dds_::MotionRequest_>::create(
      **participant, {mrac::dds::QosPreset::kCommand, {}, {}, {}}, on_request);
  if (!ros_requests) {
    return mrac::service::failure(ros_requests.error());
  }
  mrac::service::install_stop_handlers();
  spdlog::info("publishing rt/joint_states (sensor_msgs::msg::dds_::JointState_) at {} Hz",
               rate_hz);
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(1.0 / rate_hz));
  auto next = std::chrono::steady_clock::now();
  std::uint64_t published = 0;
  while (!mrac::service::stop_requested()) {
    next += period;
    std::this_thread::sleep_until(next);
    std::optional<sensor_msgs::msg::dds_::JointState_> message;
    std::array<std::optional<mrac_msgs::msg::dds_::JointState_>, 4> per_joint;
    {
      std::lock_guard lock(mutex);
      message = bridge.message();
      for (int j = 1; j <= mrac::ros2_bridge::kJointCount; ++j) {
        per_joint[static_cast<std::size_t>(j - 1)] = bridge.joint(j);
      }
    }
    if (message && (*out)->write(*message)) {
      ++published;
    }
    for (const auto& j : per_joint) {
      if (j) {
        (*joints)->write(*j);
      }
    }
  }
  std::lock_guard lock(mutex);
  spdlog::info("stopped: {} messages published, {} JointState samples ignored", published,
               bridge.ignored());
  return mrac::service::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  return mrac::service::run_main(
      {.program = "mrac-ros2-bridge",
       .about = "mrac-ros2-bridge: our JointState as ROS 2 sensor_msgs/JointState on /joint_states",
       .report = mrac::service::Report::kStderr},
      argc, argv, run);
}
