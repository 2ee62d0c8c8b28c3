#pragma once
/// Atomic replacement of a small file: a reader sees the old or the new text, never a part,
/// also after a crash or power loss during the write. Blocking I/O: never on the sample path.
#include <string>

#include "mrac/common/error.hpp"

namespace mrac::joint {

/// Writes `text` to "<path>.tmp", fsyncs it, renames it over `path` and fsyncs the folder.
/// The error names the path and the failed step.
Result<void> write_file_atomically(const std::string& path, const std::string& text);

}  // namespace mrac::joint
