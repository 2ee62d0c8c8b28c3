#pragma once
// Reading config text safely, before yaml-cpp builds nodes from it (private to mrac_config).
#include <cstddef>
#include <string>

#include "mrac/common/error.hpp"
#include "mrac/config/config_node.hpp"

namespace mrac::config {

/// "<source>: the <what> is N bytes, over the limit of kMaxConfigFileBytes bytes".
std::string too_big(const std::string& source, const char* what, std::size_t bytes);

/// The whole text of a regular file of at most kMaxConfigFileBytes. A directory, FIFO,
/// device or socket is refused from stat() alone, so it is never opened or read.
Result<std::string> read_config_file(const std::string& path);

/// Checks every mapping of the first document in `text`: each key must be a plain scalar
/// (not a list, mapping, alias or empty) and appear once. Errors name `source`, the key path
/// and the line. A YAML syntax error is thrown as YAML::Exception (it wins over a key error).
Result<void> check_keys(const std::string& text, const std::string& source);

}  // namespace mrac::config
