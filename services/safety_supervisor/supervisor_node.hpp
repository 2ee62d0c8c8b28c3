#pragma once
/// mrac-supervisor: wires the DDS topics to the pure safety state machine and publishes
/// SafetyState at >= 20 Hz and on every change.
#include <array>
#include <cstdint>
#include <memory>
#include <mutex>

#include "mrac/dds/publisher.hpp"
#include "mrac/dds/subscriber.hpp"
#include "mrac/safety/supervisor.hpp"

namespace mrac::supervisor {

struct NodeConfig {
  safety::SupervisorConfig safety;
  double rate_hz = 100.0;          ///< evaluation rate of the timers
  double publish_rate_hz = 50.0;   ///< SafetyState rate (>= 20 Hz)
  double control_rate_hz = 100.0;  ///< the loop topics' rate (for their QoS)
  /// Joints with a standby controller: "mrac-joint-N-backup" is that joint's controller too.
  std::array<bool, safety::kJointCount> standby{};
};

class SupervisorNode {
 public:
  SupervisorNode(dds::Participant& participant, const NodeConfig& config);
  Result<void> configure();
  /// Runs until a stop signal. Returns the exit code.
  int run();

 private:
  void publish(std::int64_t now_realtime_ns);
  void watch_gateway(const msg::GatewayStatus& status, std::int64_t now_ns);

  dds::Participant& participant_;
  NodeConfig config_;
  std::mutex mutex_;  // the supervisor is not a sample-path process; callbacks meet here
  safety::Supervisor supervisor_;
  std::uint64_t counter_ = 0;
  std::uint64_t published_changes_ = ~0ULL;
  std::array<std::uint16_t, safety::kJointCount> last_emcy_{};
  std::array<std::uint64_t, safety::kJointCount> last_state_seq_{};
  std::uint64_t backwards_state_seq_ = 0;
  // Only the gateway's, the planner's and joint N's controller's samples count (by participant
  // name until DDS Security authenticates them); the others are counted and ignored.
  const dds::NamedPeers* gateway_peers_ = nullptr;
  const dds::NamedPeers* planner_peers_ = nullptr;
  std::array<const dds::NamedPeers*, safety::kJointCount> controller_peers_{};
  std::array<const dds::NamedPeers*, safety::kJointCount> backup_peers_{};  ///< null: none
  std::uint64_t foreign_samples_ = 0;
  std::int64_t planner_end_ns_ = 0;  ///< monotonic; when the planner announced its end (0: not)
  std::unique_ptr<dds::Publisher<msg::SafetyState>> safety_pub_;
  std::unique_ptr<dds::Subscriber<msg::JointState>> state_sub_;
  std::unique_ptr<dds::Subscriber<msg::JointSetpoint>> setpoint_sub_;
  std::unique_ptr<dds::Subscriber<msg::JointCommand>> command_sub_;
  std::unique_ptr<dds::Subscriber<msg::GatewayStatus>> gateway_sub_;
  std::unique_ptr<dds::Subscriber<msg::SafetyCommand>> command_in_sub_;
  std::unique_ptr<dds::Subscriber<msg::MotionResult>> result_sub_;
};

/// SafetyState QoS: published at `publish_rate_hz`; a reader misses its deadline after
/// 5 publication periods.
dds::TopicQos safety_state_qos(double publish_rate_hz);

}  // namespace mrac::supervisor
