#include "input_checks.hpp"

#include <cmath>

#include "mrac/msg/wire.hpp"

namespace mrac::joint {

const char* to_string(Verdict verdict) noexcept {
  switch (verdict) {
    case Verdict::kAccept:
      return "accepted";
    case Verdict::kOtherJoint:
      return "another joint";
    case Verdict::kWrongJoint:
      return "wrong joint_id";
    case Verdict::kNonFinite:
      return "non-finite value";
    case Verdict::kOutOfLimits:
      return "outside the joint limits";
    case Verdict::kStampTooOld:
      return "stale timestamp";
    case Verdict::kStampAhead:
      return "timestamp in the future";
    case Verdict::kDuplicate:
      return "duplicated seq";
    case Verdict::kBackwards:
      return "backwards seq";
  }
  return "unknown";
}

Verdict InputChecks::check_joint(std::uint32_t joint_id) const noexcept {
  if (joint_id < 1 || joint_id > static_cast<std::uint32_t>(wire::kJointCount)) {
    return Verdict::kWrongJoint;
  }
  return static_cast<int>(joint_id) == limits_.joint_id ? Verdict::kAccept : Verdict::kOtherJoint;
}

Verdict InputChecks::check_state(const StateSample& s, std::uint64_t writer_id,
                                 std::int64_t now_ns) noexcept {
  if (const Verdict v = check_joint(s.joint_id); v != Verdict::kAccept) {
    return v;
  }
  if (!std::isfinite(s.position_rad) || !std::isfinite(s.velocity_rad_s)) {
    return Verdict::kNonFinite;
  }
  if (const Verdict v = check_stamp(s.stamp_ns, now_ns, limits_.max_sample_age_ns);
      v != Verdict::kAccept) {
    return v;
  }
  return state_guard_.check(writer_id, s.seq);
}

Verdict InputChecks::check_setpoint(const SetpointSample& s, std::uint64_t writer_id,
                                    std::int64_t now_ns) noexcept {
  if (const Verdict v = check_joint(s.joint_id); v != Verdict::kAccept) {
    return v;
  }
  if (!std::isfinite(s.position_rad) || !std::isfinite(s.velocity_rad_s) ||
      !std::isfinite(s.acceleration_rad_s2)) {
    return Verdict::kNonFinite;
  }
  if (s.position_rad < limits_.min_position_rad || s.position_rad > limits_.max_position_rad ||
      std::abs(s.velocity_rad_s) > limits_.max_setpoint_velocity_rad_s) {
    return Verdict::kOutOfLimits;
  }
  if (const Verdict v = check_stamp(s.stamp_ns, now_ns, limits_.max_sample_age_ns);
      v != Verdict::kAccept) {
    return v;
  }
  return setpoint_guard_.check(writer_id, s.seq);
}

}  // namespace mrac::joint
