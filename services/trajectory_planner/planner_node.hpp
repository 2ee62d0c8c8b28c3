#pragma once
/// mrac-planner's node: wires JointState, SafetyState and MotionRequest to the pure planning
/// core and publishes JointSetpoint per docs/topics.md "Cycle pairing". Configure (create()),
/// then run() until SIGTERM or the end of --duration.
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "mrac/dds/publisher.hpp"
#include "mrac/dds/subscriber.hpp"
#include "mrac/msg/wire.hpp"
#include "mrac/planning/planner.hpp"
#include "spsc_queue.hpp"

namespace mrac::planner {

/// The trajectory that starts at seq₀.
struct StartTrajectory {
  bool sine = true;                    ///< false: hold where the arm is
  planning::SineJoints sine_joints{};  ///< eq. (19) per joint
};

struct NodeConfig {
  planning::ArmLimits limits{};
  std::chrono::nanoseconds period{10'000'000};
  StartTrajectory start;
  double duration_s = 0.0;  ///< trajectory seconds, then hold and exit; 0 = until SIGTERM
  /// The first setpoints wait until this participant's JointSetpoint readers matched
  /// (lock-step runs: mrac-record, so that the recording holds every setpoint; under DDS
  /// Security each pair of participants matches on its own, seconds apart). Empty: no wait.
  std::string observer;
  double observer_timeout_s = 30.0;  ///< ... or this long after the first JointState (a warning)
};

class PlannerNode {
 public:
  static Result<std::unique_ptr<PlannerNode>> create(dds::Participant& participant,
                                                     const NodeConfig& config);
  PlannerNode(const PlannerNode&) = delete;
  PlannerNode& operator=(const PlannerNode&) = delete;

  /// Logs what the cycle thread reports until a stop signal (or the end of --duration).
  /// Returns the exit code.
  int run();

 private:
  /// What the cycle thread tells the logging thread.
  struct Event {
    enum class Kind : std::uint8_t {
      kStarted,
      kHeldAwayFromStart,
      kStopping,
      kHeldAfterStop,
      kAccepted,
      kRejected,
      kUnknownKind,
      kNotRunning,
      kDurationEnded,
      kDone,     ///< the accepted request's motion ended where it was planned to
      kAborted,  ///< a stop, a newer request or the end of the run cut it short
    };
    /// kAborted: why.
    enum class Cause : std::uint8_t { kNone, kStop, kSuperseded, kRunEnded };
    Kind kind = Kind::kStarted;
    std::uint64_t seq = 0;
    std::uint64_t request_id = 0;
    std::uint8_t request_kind = 0;
    std::uint8_t safety_state = 0;
    planning::GoalCheck check;
    double duration_s = 0.0;       ///< accepted: planned motion time
    double start_error_rad = 0.0;  ///< started: largest |measured − q(0)|
    Cause cause = Cause::kNone;
    std::uint64_t superseded_by = 0;  ///< kAborted by kSuperseded: the newer request
  };

  /// The accepted request whose motion runs, until done or aborted.
  struct ActiveRequest {
    std::uint64_t request_id = 0;
    std::uint8_t kind = 0;
    std::optional<std::uint64_t> end_seq;  ///< none: runs until the next request
  };

  /// The samples of the cycle being collected.
  struct CycleInput {
    std::uint64_t seq = 0;
    std::uint8_t joints_seen = 0;  ///< bit i: joint i+1
    bool all_enabled = true;       ///< JointState flag bit 1 on every sample of the cycle
  };

  PlannerNode(const NodeConfig& config);

  void on_joint_state(const msg::JointState& state) noexcept;
  void on_safety_state(const msg::SafetyState& state) noexcept;
  void on_motion_request(const msg::MotionRequest& request) noexcept;

  /// Once per cycle `input.seq`: reacts to safety and requests, publishes setpoints.
  /// Real-time: no allocation, locks or I/O.
  void act(const CycleInput& input) noexcept;
  void start_trajectory(std::uint64_t seq) noexcept;
  void apply_requests(std::uint64_t seq, bool accepting) noexcept;
  void publish(std::uint64_t seq) noexcept;
  /// Whether config_.observer's readers matched (latched once true), or the wait timed out.
  bool observer_ready() noexcept;
  /// Joint `i`'s setpoints of cycles `seq` and seq + 1 again, as first written but for a new
  /// stamp: the answer to JointState `seq` of joint i arriving a second time after the cycle
  /// was acted on (the gateway's lock-step retry; in real time the gateway never re-sends).
  /// Real-time: no allocation, locks or I/O.
  void republish(std::size_t i, std::uint64_t seq) noexcept;
  planning::JointArray measured_positions() const noexcept;
  void report(const Event& event) noexcept;
  void abort_active(std::uint64_t seq, Event::Cause cause, std::uint64_t superseded_by) noexcept;
  void log(const Event& event) const;
  /// The reason a MotionResult carries for `event`.
  std::string result_reason(const Event& event) const;
  /// The MotionResult of a request's event (logging thread); false for the other events.
  bool publish_result(const Event& event);
  /// MotionResult status 4 (request_id 0): the run ends, the planner exits.
  void announce_end(const char* why);

  NodeConfig config_;
  double period_s_;
  planning::Planner planner_;
  /// One JointSetpoint writer per joint, each in its joint's partition (TopicQos::partition).
  std::array<std::unique_ptr<dds::Publisher<msg::JointSetpoint>>, planning::kJointCount>
      setpoint_pubs_;
  msg::JointSetpoint setpoint_msg_;
  std::unique_ptr<dds::Publisher<msg::MotionResult>> result_pub_;  ///< logging thread only

  // Cycle thread (the JointState listener) only.
  planning::MeasuredJoints measured_{};
  std::uint8_t joints_measured_ = 0;
  CycleInput cycle_;
  std::optional<std::uint64_t> last_acted_seq_;
  std::array<std::uint64_t, planning::kJointCount> state_seq_seen_{};  ///< newest per joint
  std::optional<std::uint64_t> last_published_seq_;
  std::optional<std::uint64_t> seq0_;
  std::optional<std::uint64_t> end_seq_;  ///< --duration: hold from here, exit 1 s later
  bool stopped_ = false;
  bool observer_matched_ = false;
  std::int64_t observer_wait_from_ns_ = 0;
  std::optional<ActiveRequest> active_;
  std::array<std::uint64_t, planning::kJointCount> writer_seq_{};  ///< per joint's writer
  /// Per joint, the last two setpoints written, at [seq % 2]: what republish() sends again.
  std::array<std::array<msg::JointSetpoint, 2>, planning::kJointCount> written_{};

  // Between threads.
  /// SafetyState.state (wire::SafetyStateId), or wire::kNoSafetyState.
  std::atomic<std::uint8_t> safety_state_{wire::kNoSafetyState};
  SpscQueue<msg::MotionRequest, 16> requests_;
  SpscQueue<Event, 64> events_;
  std::atomic<bool> finished_{false};
  std::atomic<bool> observer_timed_out_{false};  ///< for run() to log once
  std::atomic<std::uint64_t> cycles_{0};
  std::atomic<std::uint64_t> rejected_states_{0};
  std::atomic<std::uint64_t> incomplete_cycles_{0};
  std::atomic<std::uint64_t> republished_{0};  ///< setpoints written again (republish())
  std::atomic<std::uint64_t> rejected_requests_{0};
  std::atomic<std::uint64_t> dropped_requests_{0};
  std::atomic<std::uint64_t> dropped_events_{0};
  std::atomic<std::uint64_t> safety_deadline_misses_{0};

  // Readers last: destroyed first, so no callback outlives what it uses.
  std::unique_ptr<dds::Subscriber<msg::SafetyState>> safety_sub_;
  std::unique_ptr<dds::Subscriber<msg::MotionRequest>> request_sub_;
  std::unique_ptr<dds::Subscriber<msg::JointState>> state_sub_;
};

}  // namespace mrac::planner
