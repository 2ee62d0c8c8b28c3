#include "input_checks.hpp"

namespace mrac::joint {

const char* to_string(Verdict verdict) noexcept {
  switch (verdict) {
    case Verdict::kAccept:
      return "accepted";
    case Verdict::kWrongJoint:
      return "wrong joint_id";
    case Verdict::kNonFinite:
      return "non-finite value";
    case Verdict::kOutOfLimits:
      return "outside the joint limits";
    case Verdict::kStale:
      return "stale timestamp";
    case Verdict::kFuture:
      return "timestamp in the future";
    case Verdict::kDuplicate:
      return "duplicated seq";
    case Verdict::kBackwards:
      return "backwards seq";
  }
  return "unknown";
}

}  // namespace mrac::joint
