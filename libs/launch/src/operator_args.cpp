#include "mrac/launch/operator_args.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

#include "mrac/common/rates.hpp"

namespace mrac::launch {
namespace {

std::string quoted(std::string_view text) { return "'" + std::string(text) + "'"; }

std::string format(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

struct NumberRule {
  std::string_view name;
  double min;
  double max;
  bool min_open;  // (min, max] instead of [min, max]
  std::string_view unit;
};

constexpr NumberRule kNumberRules[] = {
    {"duration_s", 0.0, 86400.0, false, "s"},  // 0: the planner runs until stopped
    {"rate_hz", kMinControlRate_hz, kMaxControlRate_hz, false, "Hz"},  // every tool's --rate
};

struct IntegerRule {
  std::string_view name;
  std::int64_t min;
  std::int64_t max;
};

constexpr IntegerRule kIntegerRules[] = {
    {"domain", 0, 232},
    {"can_port_sim", 1024, 65535},
    {"can_port_gw", 1024, 65535},
};

struct ChoiceRule {
  std::string_view name;
  std::vector<std::string_view> allowed;
};

const ChoiceRule kChoiceRules[] = {
    {"law", {"mrac", "mrac_dr", "pid", "tde_ntsm"}},
    {"lockstep", {"true", "false"}},
    {"log_level", {"trace", "debug", "info", "warn", "error", "off"}},
    {"protection", {"NONE", "SIGN", "ENCRYPT"}},  // DDS Security (docs/security.md)
};

std::string range_text(double min, double max, bool min_open) {
  return (min_open ? "(" : "[") + format(min) + ", " + format(max) + "]";
}

Result<double> number_in(std::string_view text, double min, double max, bool min_open,
                         std::string_view what, std::string_view unit) {
  auto value = parse_number(text);
  if (!value) {
    return value;
  }
  if (*value > max || *value < min || (min_open && *value <= min)) {
    return fail(std::string(what) + std::string(text) + " is out of range " +
                range_text(min, max, min_open) + (unit.empty() ? "" : " ") + std::string(unit));
  }
  return value;
}

}  // namespace

Result<double> parse_number(std::string_view text) {
  double value = 0.0;
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (!text.empty() && *begin == '+') {
    ++begin;
  }
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (text.empty() || ec != std::errc() || ptr != end) {
    return fail(quoted(text) + " is not a number");
  }
  if (!std::isfinite(value)) {
    return fail(quoted(text) + " is not a finite number");
  }
  return value;
}

Result<std::int64_t> parse_integer(std::string_view text, std::int64_t min, std::int64_t max) {
  std::int64_t value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec != std::errc() || ptr != text.data() + text.size()) {
    return fail(quoted(text) + " is not a whole number");
  }
  if (value < min || value > max) {
    return fail(std::string(text) + " is out of range [" + std::to_string(min) + ", " +
                std::to_string(max) + "]");
  }
  return value;
}

Result<SineArgs> parse_sine_args(std::string_view text) {
  SineArgs args;
  bool have_period = false;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string_view item = text.substr(start, comma - start);
    const std::size_t eq = item.find('=');
    const std::string_view key = item.substr(0, eq);
    const std::string_view value = eq == std::string_view::npos ? "" : item.substr(eq + 1);
    if (key == "T" && eq != std::string_view::npos) {
      auto period = number_in(value, 0.0, kMaxSinePeriod_s, true, "T=", "s");
      if (!period) {
        return std::unexpected(period.error());
      }
      args.period_s = *period;
      have_period = true;
    } else if (key == "A" && eq != std::string_view::npos) {
      auto amplitude = number_in(value, 0.0, kMaxSineAmplitude_deg, false, "A=", "deg");
      if (!amplitude) {
        return std::unexpected(amplitude.error());
      }
      args.amplitude_deg = *amplitude;
    } else {
      return fail(quoted(item) + " is not T=<period s> or A=<amplitude deg>");
    }
    start = comma + 1;
  }
  if (!have_period) {
    return fail("the period T=<s> is missing (expected T=<s>[,A=<deg>])");
  }
  return args;
}

Result<TrajectoryArg> parse_trajectory(std::string_view text) {
  constexpr std::string_view kSinePrefix = "sine:";
  TrajectoryArg arg;
  if (text == "hold") {
    return arg;
  }
  if (text.starts_with(kSinePrefix)) {
    auto sine = parse_sine_args(text.substr(kSinePrefix.size()));
    if (!sine) {
      return prefix(sine.error(), quoted(text));
    }
    arg.kind = TrajectoryArg::Kind::kSine;
    arg.sine = *sine;
    return arg;
  }
  return fail(quoted(text) + " is not 'hold' or 'sine:T=<s>[,A=<deg>]'");
}

Result<std::array<double, kJointCount>> parse_goal_deg(std::string_view text) {
  std::array<double, kJointCount> goal{};
  std::size_t count = 0;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    if (count == kJointCount) {
      return fail(quoted(text) + " has more than " + std::to_string(kJointCount) +
                  " values (one angle in degrees per joint)");
    }
    auto value = parse_number(text.substr(start, comma - start));
    if (!value) {
      return prefix(value.error(), quoted(text) + ": value " + std::to_string(count + 1));
    }
    goal.at(count++) = *value;
    start = comma + 1;
  }
  if (count != kJointCount) {
    return fail(quoted(text) + " has " + std::to_string(count) + " value(s); expected " +
                std::to_string(kJointCount) + " (one angle in degrees per joint)");
  }
  return goal;
}

Result<void> check_variable(std::string_view name, std::string_view value) {
  if (name == "trajectory") {
    auto trajectory = parse_trajectory(value);
    if (!trajectory) {
      return std::unexpected(trajectory.error());
    }
    return {};
  }
  if (name == "out" && value.empty()) {
    return fail("the output folder must not be empty");
  }
  for (const auto& rule : kNumberRules) {
    if (rule.name == name) {
      auto number = number_in(value, rule.min, rule.max, rule.min_open, "", rule.unit);
      if (!number) {
        return std::unexpected(number.error());
      }
      return {};
    }
  }
  for (const auto& rule : kIntegerRules) {
    if (rule.name == name) {
      auto integer = parse_integer(value, rule.min, rule.max);
      if (!integer) {
        return std::unexpected(integer.error());
      }
      return {};
    }
  }
  for (const auto& rule : kChoiceRules) {
    if (rule.name == name) {
      if (std::find(rule.allowed.begin(), rule.allowed.end(), value) != rule.allowed.end()) {
        return {};
      }
      std::string list;
      for (const auto allowed : rule.allowed) {
        list += (list.empty() ? "" : ", ") + std::string(allowed);
      }
      return fail(quoted(value) + " is not one of: " + list);
    }
  }
  return {};
}

std::vector<std::string> known_variables() {
  std::vector<std::string> out;
  out.emplace_back("trajectory: hold | sine:T=<s>[,A=<deg>], T in (0, 3600] s, A in [0, 180] deg");
  for (const auto& rule : kNumberRules) {
    out.push_back(std::string(rule.name) + ": " + range_text(rule.min, rule.max, rule.min_open) +
                  " " + std::string(rule.unit));
  }
  for (const auto& rule : kIntegerRules) {
    out.push_back(std::string(rule.name) + ": [" + std::to_string(rule.min) + ", " +
                  std::to_string(rule.max) + "]");
  }
  for (const auto& rule : kChoiceRules) {
    std::string list;
    for (const auto allowed : rule.allowed) {
      list += (list.empty() ? "" : " | ") + std::string(allowed);
    }
    out.push_back(std::string(rule.name) + ": " + list);
  }
  out.emplace_back("out: a folder (relative to the current directory)");
  out.emplace_back("secure: a make-pki folder; every DDS process runs secured (\"\": off)");
  return out;
}

}  // namespace mrac::launch
