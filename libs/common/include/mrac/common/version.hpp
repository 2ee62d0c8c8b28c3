#pragma once
/// The build's version: `git describe --always --dirty --tags` of the source tree at build
/// time (cmake/MracVersionScript.cmake), e.g. "cb604a9-dirty". Every tool prints it for
/// `--version`.
#include <string_view>

namespace mrac {

std::string_view build_version() noexcept;

}  // namespace mrac
