#pragma once
/// Where things are: a tool finds its sibling executables next to itself, and `deploy/` from
/// its own location (build/bin/../../deploy) or from `--root`.
#include <filesystem>
#include <string>

#include "mrac/common/error.hpp"

namespace mrac::service {

/// The directory holding this executable (from /proc/self/exe).
std::filesystem::path executable_dir();

/// The repository/installation root: `root_override` when not empty, else found from the
/// executable's location (the first ancestor holding deploy/dds/loopback.xml, or an installed
/// share/mrac-arm/deploy/dds/loopback.xml, e.g. /usr/bin -> /usr/share/mrac-arm), else the
/// source tree the build came from (an out-of-tree build).
Result<std::filesystem::path> project_root(const std::string& root_override);

/// A sibling executable, e.g. sibling_executable("mrac-gateway").
std::filesystem::path sibling_executable(const std::string& name);

/// `path` itself when absolute or existing relative to the cwd, else relative to `root`.
std::filesystem::path resolve(const std::filesystem::path& root, const std::string& path);

}  // namespace mrac::service
