#pragma once
// Parameter checks for the laws' create()/validate(): set-up code only.
#include <sstream>
#include <string>
#include <string_view>

#include "mrac/common/error.hpp"

namespace mrac::control::detail {

inline std::string number_text(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

/// `ok` or an error "what: value requirement", e.g. "gamma1: -1 must be >= 0".
inline Result<void> check(bool ok, std::string_view what, double value,
                          std::string_view requirement) {
  if (ok) {
    return {};
  }
  return fail(std::string(what) + ": " + number_text(value) + " " + std::string(requirement));
}

inline Result<void> check_positive(std::string_view what, double value) {
  return check(value > 0.0 && value < 1e300, what, value, "must be finite and > 0");
}

inline Result<void> check_non_negative(std::string_view what, double value) {
  return check(value >= 0.0 && value < 1e300, what, value, "must be finite and >= 0");
}

inline Result<void> check_finite(std::string_view what, double value) {
  return check(value > -1e300 && value < 1e300, what, value, "must be finite");
}

}  // namespace mrac::control::detail
