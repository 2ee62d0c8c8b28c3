#pragma once
/// Error vocabulary for set-up code: parsing, opening buses, creating DDS entities.
/// Hot paths never use this; they return small status enums.
#include <expected>
#include <string>
#include <utility>

namespace mrac {

/// One clear, human-readable message naming what is wrong (file, key, value, range).
struct Error {
  std::string message;
};

template <class T>
using Result = std::expected<T, Error>;

/// Shorthand: `return fail("bus: unknown scheme 'x'");`
inline std::unexpected<Error> fail(std::string message) {
  return std::unexpected<Error>(Error{std::move(message)});
}

/// Prefixes an error with context: `return prefix(r.error(), "robot.yaml")`.
inline std::unexpected<Error> prefix(const Error& error, const std::string& context) {
  return fail(context + ": " + error.message);
}

}  // namespace mrac
