#pragma once
// Internal: string building for set-up error messages. Appending to one reserved string also
// avoids GCC 12's false -Wrestrict on `"literal" + std::string(...)` at -O2.
#include <initializer_list>
#include <string>
#include <string_view>

namespace mrac::can::detail {

inline std::string cat(std::initializer_list<std::string_view> parts) {
  std::size_t size = 0;
  for (const std::string_view part : parts) {
    size += part.size();
  }
  std::string text;
  text.reserve(size);
  for (const std::string_view part : parts) {
    text.append(part);
  }
  return text;
}

}  // namespace mrac::can::detail
