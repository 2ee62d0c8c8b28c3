#include "mrac/planning/planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mrac::planning {
namespace {

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};

PlannedCycle at_rest(const JointArray& position_rad, MotionMode mode) noexcept {
  PlannedCycle out;
  for (std::size_t i = 0; i < kJointCount; ++i) {
    out.joints[i] = {position_rad[i], 0.0, 0.0};
  }
  out.mode = mode;
  return out;
}

}  // namespace

Planner::Planner(const ArmLimits& limits, double period_s) noexcept
    : limits_(limits), period_s_(period_s) {}

double Planner::time_s(std::uint64_t seq) const noexcept {
  // Signed: a cycle before the start gives t < 0.
  return static_cast<double>(static_cast<std::int64_t>(seq - start_seq_)) * period_s_;
}

void Planner::begin(Segment segment, std::uint64_t seq) noexcept {
  segment_ = segment;
  start_seq_ = seq;
}

void Planner::hold(const JointArray& position_rad, std::uint64_t seq) noexcept {
  begin(HoldSegment{position_rad}, seq);
}

void Planner::hold_current(std::uint64_t seq) noexcept {
  const PlannedCycle now = sample(seq);
  JointArray position_rad{};
  for (std::size_t i = 0; i < kJointCount; ++i) {
    position_rad[i] = now.joints[i].position_rad;
  }
  hold(position_rad, seq);
}

GoalCheck Planner::start_sine(const SineJoints& sine, double duration_s,
                              std::uint64_t seq) noexcept {
  if (const GoalCheck check = check_sine(sine, limits_); !check.ok()) {
    return check;
  }
  if (const GoalCheck check = check_duration(duration_s); !check.ok()) {
    return check;
  }
  SineSegment segment{sine, duration_s, {}, 0.0};
  if (duration_s > 0.0) {
    for (std::size_t i = 0; i < kJointCount; ++i) {
      segment.brakes[i] = ControlledStop(sine_setpoint(sine[i], duration_s),
                                         limits_[i].acceleration_rad_s2, limits_[i].jerk_rad_s3);
      segment.brake_s = std::max(segment.brake_s, segment.brakes[i].duration_s());
      const double end_rad = segment.brakes[i].final_position_rad();
      if (end_rad < limits_[i].min_position_rad || end_rad > limits_[i].max_position_rad) {
        return {Rejection::kBrakeOutsideLimits,
                static_cast<std::uint8_t>(i + 1),
                Quantity::kPosition,
                end_rad,
                limits_[i].min_position_rad,
                limits_[i].max_position_rad};
      }
    }
  }
  begin(segment, seq);
  return {};
}

GoalCheck Planner::start_sine_from_current(const JointArray& amplitude_rad,
                                           const JointArray& phase_rad, double period_s,
                                           double duration_s, std::uint64_t seq) noexcept {
  const PlannedCycle now = sample(seq);
  SineJoints sine{};
  for (std::size_t i = 0; i < kJointCount; ++i) {
    sine[i] = {now.joints[i].position_rad - amplitude_rad[i] * std::sin(phase_rad[i]),
               amplitude_rad[i], period_s, phase_rad[i]};
  }
  return start_sine(sine, duration_s, seq);
}

GoalCheck Planner::start_move(const JointArray& goal_rad, double velocity_scale,
                              std::uint64_t seq) noexcept {
  if (const GoalCheck check = check_goal(goal_rad, limits_); !check.ok()) {
    return check;
  }
  if (const GoalCheck check = check_velocity_scale(velocity_scale); !check.ok()) {
    return check;
  }
  const SynchronisedMove move(sample(seq).joints, goal_rad, limits_, velocity_scale);
  for (std::size_t i = 0; i < kJointCount; ++i) {
    const double start_rad = move.travel_start_rad()[i];
    if (start_rad < limits_[i].min_position_rad || start_rad > limits_[i].max_position_rad) {
      return {Rejection::kBrakeOutsideLimits,
              static_cast<std::uint8_t>(i + 1),
              Quantity::kPosition,
              start_rad,
              limits_[i].min_position_rad,
              limits_[i].max_position_rad};
    }
  }
  begin(MoveSegment{move}, seq);
  return {};
}

void Planner::begin_stop(const JointSetpoints& from, MotionMode mode, std::uint64_t seq) noexcept {
  StopSegment segment;
  segment.mode = mode;
  for (std::size_t i = 0; i < kJointCount; ++i) {
    segment.stops[i] =
        ControlledStop(from[i], limits_[i].acceleration_rad_s2, limits_[i].jerk_rad_s3);
    segment.duration_s = std::max(segment.duration_s, segment.stops[i].duration_s());
  }
  begin(segment, seq);
}

void Planner::stop(const MeasuredJoints& measured, std::uint64_t seq) noexcept {
  JointSetpoints from{};
  for (std::size_t i = 0; i < kJointCount; ++i) {
    from[i] = {measured[i].position_rad, measured[i].velocity_rad_s, 0.0};
  }
  begin_stop(from, MotionMode::kControlledStop, seq);
}

void Planner::brake_and_hold(std::uint64_t seq) noexcept {
  begin_stop(sample(seq).joints, MotionMode::kHold, seq);
}

PlannedCycle Planner::sample(std::uint64_t seq) const noexcept {
  const double t_s = time_s(seq);
  return std::visit(
      Overloaded{
          [](const HoldSegment& s) { return at_rest(s.position_rad, MotionMode::kHold); },
          [t_s](const SineSegment& s) {
            PlannedCycle out;
            const bool braking = s.duration_s > 0.0 && t_s >= s.duration_s;
            for (std::size_t i = 0; i < kJointCount; ++i) {
              out.joints[i] =
                  braking ? s.brakes[i].sample(t_s - s.duration_s) : sine_setpoint(s.sine[i], t_s);
            }
            out.mode =
                braking && t_s - s.duration_s >= s.brake_s ? MotionMode::kHold : MotionMode::kSine;
            return out;
          },
          [t_s](const MoveSegment& s) {
            return PlannedCycle{s.move.sample(t_s), t_s < s.move.duration_s()
                                                        ? MotionMode::kPointToPoint
                                                        : MotionMode::kHold};
          },
          [t_s](const StopSegment& s) {
            PlannedCycle out;
            for (std::size_t i = 0; i < kJointCount; ++i) {
              out.joints[i] = s.stops[i].sample(t_s);
            }
            out.mode = t_s < s.duration_s ? s.mode : MotionMode::kHold;
            return out;
          },
      },
      segment_);
}

double Planner::segment_duration_s() const noexcept {
  return std::visit(Overloaded{
                        [](const HoldSegment&) { return 0.0; },
                        [](const SineSegment& s) {
                          return s.duration_s > 0.0 ? s.duration_s + s.brake_s
                                                    : std::numeric_limits<double>::infinity();
                        },
                        [](const MoveSegment& s) { return s.move.duration_s(); },
                        [](const StopSegment& s) { return s.duration_s; },
                    },
                    segment_);
}

}  // namespace mrac::planning
