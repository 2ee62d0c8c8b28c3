#include "mrac/drive/drive_params.hpp"

namespace mrac::drive {

std::optional<AbortConnectionOption> abort_connection_option_from(std::int16_t code) noexcept {
  if (code < 0 || code > 3) {
    return std::nullopt;
  }
  return static_cast<AbortConnectionOption>(code);
}

std::optional<QuickStopOption> quick_stop_option_from(std::int16_t code) noexcept {
  switch (code) {
    case 0:
    case 1:
    case 2:
    case 5:
    case 6:
      return static_cast<QuickStopOption>(code);
    default:
      return std::nullopt;
  }
}

}  // namespace mrac::drive
