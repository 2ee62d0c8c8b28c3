#pragma once
/// Checks a joint controller applies to every DDS sample before it trusts it
/// (docs/safety.md, bad data). Pure: plain values in, a verdict out; no DDS types.
#include <cstdint>

namespace mrac::joint {

enum class Verdict : std::uint8_t {
  kAccept,
  kOtherJoint,  ///< a valid sample of another joint: ignored, not a rejection
  kWrongJoint,
  kNonFinite,
  kOutOfLimits,
  kStampTooOld,  ///< the source stamp is older than the allowed age
  kStampAhead,   ///< the source stamp is further ahead of now than the allowed age
  kDuplicate,
  kBackwards,
};

const char* to_string(Verdict verdict) noexcept;

/// Per-writer sequence tracking: a duplicate or backwards seq from the same writer is
/// rejected; a new writer (a restarted publisher) starts a new sequence.
class SequenceGuard {
 public:
  Verdict check(std::uint64_t writer_id, std::uint64_t seq) noexcept {
    if (writer_id != writer_id_ || !started_) {
      writer_id_ = writer_id;
      started_ = true;
      last_ = seq;
      return Verdict::kAccept;
    }
    if (seq == last_) {
      return Verdict::kDuplicate;
    }
    if (seq < last_) {
      return Verdict::kBackwards;
    }
    last_ = seq;
    return Verdict::kAccept;
  }

 private:
  std::uint64_t writer_id_ = 0;
  std::uint64_t last_ = 0;
  bool started_ = false;
};

/// Per-writer sequence tracking for a sample that may come again: in lock-step the planner
/// re-publishes a cycle's setpoints when the gateway re-sends that cycle's JointState
/// (docs/topics.md, "Cycle pairing"). Each seq is accepted once: again it is a duplicate. A
/// seq older than the newest that was not seen yet (the one a late match or a lost sample
/// missed) is accepted within `window` of the newest, older ones are backwards. A window of 1
/// accepts only a newer seq (SequenceGuard's rule). A new writer starts a new sequence.
class SequenceWindow {
 public:
  static constexpr std::uint64_t kMaxWindow = 32;

  /// `window` 1 to kMaxWindow.
  explicit SequenceWindow(std::uint64_t window) noexcept
      : window_(window < 1 ? 1 : (window > kMaxWindow ? kMaxWindow : window)) {}

  Verdict check(std::uint64_t writer_id, std::uint64_t seq) noexcept {
    if (writer_id != writer_id_ || !started_) {
      writer_id_ = writer_id;
      started_ = true;
      newest_ = seq;
      seen_ = 1;
      return Verdict::kAccept;
    }
    if (seq > newest_) {
      const std::uint64_t ahead = seq - newest_;
      seen_ = (ahead >= kMaxWindow ? 0U : seen_ << ahead) | 1U;
      newest_ = seq;
      return Verdict::kAccept;
    }
    const std::uint64_t back = newest_ - seq;
    if (back >= window_) {
      return Verdict::kBackwards;
    }
    const std::uint32_t bit = 1U << back;
    if ((seen_ & bit) != 0) {
      return Verdict::kDuplicate;
    }
    seen_ |= bit;
    return Verdict::kAccept;
  }

 private:
  std::uint64_t window_;
  std::uint64_t writer_id_ = 0;
  std::uint64_t newest_ = 0;
  std::uint32_t seen_ = 0;  ///< bit n: newest_ − n was accepted
  bool started_ = false;
};

/// A source stamp older than `max_age_ns` or more than `max_age_ns` ahead of `now_ns`.
constexpr Verdict check_stamp(std::int64_t stamp_ns, std::int64_t now_ns,
                              std::int64_t max_age_ns) noexcept {
  if (stamp_ns < now_ns - max_age_ns) {
    return Verdict::kStampTooOld;
  }
  if (stamp_ns > now_ns + max_age_ns) {
    return Verdict::kStampAhead;
  }
  return Verdict::kAccept;
}

/// The fields of a JointState that the checks read.
struct StateSample {
  std::uint32_t joint_id = 0;
  std::uint64_t seq = 0;
  std::int64_t stamp_ns = 0;
  double position_rad = 0.0, velocity_rad_s = 0.0;
};

/// The fields of a JointSetpoint that the checks read.
struct SetpointSample {
  std::uint32_t joint_id = 0;
  std::uint64_t seq = 0;
  std::int64_t stamp_ns = 0;
  double position_rad = 0.0, velocity_rad_s = 0.0, acceleration_rad_s2 = 0.0;
};

struct CheckLimits {
  int joint_id = 1;  ///< 1-4: the controller's own joint
  double min_position_rad = -3.2;
  double max_position_rad = 3.2;
  double max_setpoint_velocity_rad_s = 10.0;
  std::int64_t max_sample_age_ns = 500'000'000;
  /// Setpoints: how far below the newest seq an unseen one is still accepted (SequenceWindow):
  /// 1 (only newer) in real time; lock-step, where the planner re-sends, up to 32.
  std::uint64_t setpoint_window = 1;
};

/// Every check of one controller's inputs, in order: joint id, finite values, limits
/// (setpoints), stamp age, then the writer's sequence (SequenceGuard for states,
/// SequenceWindow for setpoints).
class InputChecks {
 public:
  explicit InputChecks(const CheckLimits& limits) noexcept
      : limits_(limits), setpoint_guard_(limits.setpoint_window) {}
  /// Real-time: no allocation, locks or I/O.
  Verdict check_state(const StateSample& s, std::uint64_t writer_id, std::int64_t now_ns) noexcept;
  /// Real-time: no allocation, locks or I/O.
  Verdict check_setpoint(const SetpointSample& s, std::uint64_t writer_id,
                         std::int64_t now_ns) noexcept;

 private:
  Verdict check_joint(std::uint32_t joint_id) const noexcept;

  CheckLimits limits_;
  SequenceGuard state_guard_;
  SequenceWindow setpoint_guard_;
};

}  // namespace mrac::joint
