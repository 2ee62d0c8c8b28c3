#pragma once
/// The trajectory planner's core: one active segment (hold, sinusoid, point-to-point move or
/// controlled stop) for all joints, sampled per gateway cycle. Time is counted in cycles,
/// t = (seq − start_seq)·period, as docs/topics.md "Cycle pairing" defines it. Every new
/// segment starts from the setpoint state at its start cycle (a stop: from the measured state).
#include <cstdint>
#include <variant>

#include "mrac/planning/controlled_stop.hpp"
#include "mrac/planning/goal_check.hpp"
#include "mrac/planning/sine.hpp"
#include "mrac/planning/synchronised_move.hpp"
#include "mrac/planning/types.hpp"

namespace mrac::planning {

/// The setpoints of one cycle.
struct PlannedCycle {
  JointSetpoints joints{};
  MotionMode mode = MotionMode::kHold;
};

class Planner {
 public:
  /// Holds 0 rad from cycle 0. `limits` all > 0 and `period_s` > 0 (validated by the caller).
  Planner(const ArmLimits& limits, double period_s) noexcept;

  /// Holds `position_rad` at rest from cycle `seq` on.
  void hold(const JointArray& position_rad, std::uint64_t seq) noexcept;
  /// Holds the setpoint position of cycle `seq` at rest from `seq` on.
  void hold_current(std::uint64_t seq) noexcept;

  /// The sinusoids `sine` with t = 0 at cycle `seq` (eq. 19). When `duration_s` > 0, every
  /// joint brakes to rest at t = duration_s (a controlled stop) and holds; 0 runs until
  /// replaced. Unchanged when rejected.
  GoalCheck start_sine(const SineJoints& sine, double duration_s, std::uint64_t seq) noexcept;
  /// The same with each offset chosen so that q(0) is the setpoint position at cycle `seq`.
  GoalCheck start_sine_from_current(const JointArray& amplitude_rad, const JointArray& phase_rad,
                                    double period_s, double duration_s, std::uint64_t seq) noexcept;

  /// A synchronised move from the setpoint state at cycle `seq` to `goal_rad`, with the
  /// velocity limits scaled by `velocity_scale` ∈ (0, 1]. Unchanged when rejected.
  GoalCheck start_move(const JointArray& goal_rad, double velocity_scale,
                       std::uint64_t seq) noexcept;

  /// A controlled stop of every joint from its measured state at cycle `seq`, then hold
  /// (mode kControlledStop until at rest).
  void stop(const MeasuredJoints& measured, std::uint64_t seq) noexcept;
  /// Brakes every joint from its setpoint state at cycle `seq` to rest, then holds (mode
  /// kHold throughout): a hold request that never steps the velocity.
  void brake_and_hold(std::uint64_t seq) noexcept;

  /// The setpoints for cycle `seq` (before the segment's start cycle: its start state).
  /// Real-time: no allocation, locks or I/O.
  PlannedCycle sample(std::uint64_t seq) const noexcept;

  /// Time from the segment start to the end of its motion: 0 for hold, +inf for an unbounded
  /// sinusoid [s].
  double segment_duration_s() const noexcept;
  std::uint64_t segment_start_seq() const noexcept { return start_seq_; }
  const ArmLimits& limits() const noexcept { return limits_; }
  double period_s() const noexcept { return period_s_; }

 private:
  struct HoldSegment {
    JointArray position_rad{};
  };
  struct SineSegment {
    SineJoints sine{};
    double duration_s = 0.0;  // 0 = unbounded
    std::array<ControlledStop, kJointCount> brakes{};
    double brake_s = 0.0;
  };
  struct MoveSegment {
    SynchronisedMove move;
  };
  struct StopSegment {
    std::array<ControlledStop, kJointCount> stops{};
    double duration_s = 0.0;
    MotionMode mode = MotionMode::kControlledStop;  // while braking
  };
  using Segment = std::variant<HoldSegment, SineSegment, MoveSegment, StopSegment>;

  double time_s(std::uint64_t seq) const noexcept;
  void begin_stop(const JointSetpoints& from, MotionMode mode, std::uint64_t seq) noexcept;
  void begin(Segment segment, std::uint64_t seq) noexcept;

  ArmLimits limits_;
  double period_s_;
  Segment segment_{HoldSegment{}};
  std::uint64_t start_seq_ = 0;
};

}  // namespace mrac::planning
