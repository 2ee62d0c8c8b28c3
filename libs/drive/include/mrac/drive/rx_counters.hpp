#pragma once
/// What became of each received frame, counted by kind (bad input is never silently dropped).
#include <cstdint>

#include "mrac/drive/cia301.hpp"

namespace mrac::drive {

enum class RxResult : std::uint8_t {
  kAccepted,
  kIgnored,  ///< well-formed, but not addressed to this node or not valid in its NMT state
  kNotClassic,
  kWrongDlc,
  kBadContent,
};

struct RxCounters {
  std::uint64_t accepted = 0;
  std::uint64_t ignored = 0;
  std::uint64_t not_classic = 0;
  std::uint64_t wrong_dlc = 0;
  std::uint64_t bad_content = 0;

  std::uint64_t bad() const noexcept { return not_classic + wrong_dlc + bad_content; }
  std::uint64_t total() const noexcept { return accepted + ignored + bad(); }

  /// Counts `result` and returns it.
  RxResult count(RxResult result) noexcept {
    switch (result) {
      case RxResult::kAccepted:
        ++accepted;
        break;
      case RxResult::kIgnored:
        ++ignored;
        break;
      case RxResult::kNotClassic:
        ++not_classic;
        break;
      case RxResult::kWrongDlc:
        ++wrong_dlc;
        break;
      case RxResult::kBadContent:
        ++bad_content;
        break;
    }
    return result;
  }
};

/// kOk -> kAccepted, kWrongId -> kIgnored, the others to their bad kind.
constexpr RxResult rx_result(DecodeStatus status) {
  switch (status) {
    case DecodeStatus::kOk:
      return RxResult::kAccepted;
    case DecodeStatus::kWrongId:
      return RxResult::kIgnored;
    case DecodeStatus::kNotClassic:
      return RxResult::kNotClassic;
    case DecodeStatus::kWrongDlc:
      return RxResult::kWrongDlc;
    case DecodeStatus::kBadContent:
      break;
  }
  return RxResult::kBadContent;
}

}  // namespace mrac::drive
