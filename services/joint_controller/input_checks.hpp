#pragma once
/// Checks a joint controller applies to every DDS sample before it trusts it (issue 6).
#include <cstdint>

namespace mrac::joint {

enum class Verdict : std::uint8_t {
  kAccept,
  kWrongJoint,
  kNonFinite,
  kOutOfLimits,
  kStale,
  kFuture,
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

/// A source stamp older than `max_age_ns` or more than `max_age_ns` ahead of `now_ns`.
constexpr Verdict check_stamp(std::int64_t stamp_ns, std::int64_t now_ns,
                              std::int64_t max_age_ns) noexcept {
  if (stamp_ns < now_ns - max_age_ns) {
    return Verdict::kStale;
  }
  if (stamp_ns > now_ns + max_age_ns) {
    return Verdict::kFuture;
  }
  return Verdict::kAccept;
}

}  // namespace mrac::joint
