#pragma once
/// Numbers and strings as text, and the few JSON pieces the reports and summaries are written
/// with. Set-up and reporting code only: these allocate.
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>
#include <system_error>

namespace mrac {

/// `value` as text: with `significant_digits` 0, the shortest text that reads back as the same
/// double (std::to_chars); otherwise printf's `%.<significant_digits>g`.
inline std::string number_text(double value, int significant_digits = 0) {
  std::array<char, 64> text{};
  if (significant_digits > 0) {
    const int n = std::snprintf(text.data(), text.size(), "%.*g", significant_digits, value);
    return n > 0 ? std::string(text.data(), static_cast<std::size_t>(n)) : std::string();
  }
  const auto [end, ec] = std::to_chars(text.data(), text.data() + text.size(), value);
  return ec == std::errc{} ? std::string(text.data(), end) : std::string();
}

/// `value` with `decimals` digits after the point: printf's `%.<decimals>f`.
inline std::string fixed_text(double value, int decimals) {
  std::array<char, 64> text{};
  const int n = std::snprintf(text.data(), text.size(), "%.*f", decimals, value);
  return n > 0 && static_cast<std::size_t>(n) < text.size()
             ? std::string(text.data(), static_cast<std::size_t>(n))
             : std::string();
}

/// A JSON number: number_text(), and null for NaN and infinity (JSON has neither).
inline std::string json_number(double value, int significant_digits = 0) {
  if (!std::isfinite(value)) {
    return "null";
  }
  std::string text = number_text(value, significant_digits);
  return text.empty() ? "null" : text;
}

/// A JSON array of numbers, "[1, 2.5, null]".
template <class Values>
std::string json_array(const Values& values, int significant_digits = 0) {
  std::string out = "[";
  bool first = true;
  for (const double value : values) {
    out += (first ? "" : ", ") + json_number(value, significant_digits);
    first = false;
  }
  return out + "]";
}

/// A JSON array of `items`, each written by `element` (item -> std::string): "[a, b]".
template <class Items, class Element>
std::string json_list(const Items& items, Element&& element) {
  std::string out = "[";
  bool first = true;
  for (const auto& item : items) {
    out += (first ? "" : ", ") + element(item);
    first = false;
  }
  return out + "]";
}

/// A JSON string: `text` in quotes, with quotes, backslashes and control characters escaped.
inline std::string json_string(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          std::array<char, 8> escaped{};
          std::snprintf(escaped.data(), escaped.size(), "\\u%04x", static_cast<unsigned>(c));
          out += escaped.data();
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

}  // namespace mrac
