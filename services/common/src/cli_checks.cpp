#include "mrac/service/cli_checks.hpp"

#include <cmath>
#include <cstdlib>
#include <optional>
#include <sstream>

#include "mrac/common/rates.hpp"

namespace mrac::service {
namespace {

std::string range_text(double min, double max) {
  std::ostringstream out;
  out << "[" << min << ", " << max << "]";
  return out.str();
}

// "" when `text` is a finite number (in [min, max] when bounds are given), else what is
// wrong with it. strtod accepts what CLI11's own conversion accepts, "nan" and "inf" included.
std::string check_number(const std::string& text, std::optional<double> min,
                         std::optional<double> max) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size()) {
    return "'" + text + "' is not a number";
  }
  if (!std::isfinite(value)) {
    return "'" + text + "' is not a finite number";
  }
  if ((min && value < *min) || (max && value > *max)) {
    return text + " is out of range " + range_text(*min, *max);
  }
  return "";
}

}  // namespace

CLI::Validator finite_range(double min, double max) {
  return CLI::Validator([min, max](std::string& text) { return check_number(text, min, max); },
                        "FINITE in " + range_text(min, max), "FINITE_RANGE");
}

CLI::Validator finite() {
  return CLI::Validator(
      [](std::string& text) { return check_number(text, std::nullopt, std::nullopt); }, "FINITE",
      "FINITE");
}

CLI::Validator control_rate() { return finite_range(kMinControlRate_hz, kMaxControlRate_hz); }

}  // namespace mrac::service
