#pragma once
/// A checked view of one YAML mapping. Every error message names the file, the key path,
/// the bad value and the allowed range, e.g.
///   deploy/robots/arm4.yaml: joints[2].gear_ratio: -3 is out of range [1, 1000]
/// Set-up code only.
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "mrac/common/error.hpp"

namespace mrac::config {

/// Largest config file (or text) read; a bigger one is refused before it is parsed.
inline constexpr std::size_t kMaxConfigFileBytes = std::size_t{1} << 20;  // 1 MiB

class ConfigNode {
 public:
  /// Loads a YAML file. Errors name it: missing, not a regular file (a directory, FIFO or
  /// device is refused without being opened for reading), over kMaxConfigFileBytes, malformed,
  /// or with a bad key (see parse()).
  static Result<ConfigNode> load_file(const std::string& path);
  /// Parses YAML text; `source_name` stands for the file in messages. A key that is a list,
  /// a mapping, empty or an alias, and a key given twice in one mapping, are errors naming
  /// the key path and the line (yaml-cpp would throw later or keep the first silently).
  static Result<ConfigNode> parse(const std::string& text, const std::string& source_name);

  ConfigNode(YAML::Node node, std::string file, std::string path);

  bool has(std::string_view key) const;
  bool is_map() const { return node_.IsMap(); }
  bool is_sequence() const { return node_.IsSequence(); }

  /// A required finite number in [min, max].
  Result<double> number(std::string_view key, double min = -std::numeric_limits<double>::max(),
                        double max = std::numeric_limits<double>::max()) const;
  /// An optional number: `fallback` when the key is absent, checked when present.
  Result<double> number_or(std::string_view key, double fallback,
                           double min = -std::numeric_limits<double>::max(),
                           double max = std::numeric_limits<double>::max()) const;
  Result<std::int64_t> integer(std::string_view key,
                               std::int64_t min = std::numeric_limits<std::int64_t>::min(),
                               std::int64_t max = std::numeric_limits<std::int64_t>::max()) const;
  Result<std::int64_t> integer_or(
      std::string_view key, std::int64_t fallback,
      std::int64_t min = std::numeric_limits<std::int64_t>::min(),
      std::int64_t max = std::numeric_limits<std::int64_t>::max()) const;
  Result<bool> boolean(std::string_view key) const;
  Result<bool> boolean_or(std::string_view key, bool fallback) const;
  Result<std::string> string(std::string_view key) const;
  Result<std::string> string_or(std::string_view key, const std::string& fallback) const;
  /// A string that must be one of `allowed`.
  Result<std::string> choice(std::string_view key,
                             std::initializer_list<std::string_view> allowed) const;
  /// A list of exactly `count` numbers (count 0: any length), each in [min, max].
  Result<std::vector<double>> numbers(std::string_view key, std::size_t count,
                                      double min = -std::numeric_limits<double>::max(),
                                      double max = std::numeric_limits<double>::max()) const;

  /// A required child mapping.
  Result<ConfigNode> child(std::string_view key) const;
  /// A required sequence; each element is a node whose path is `key[i]`.
  Result<std::vector<ConfigNode>> list(std::string_view key) const;
  /// Keys of this mapping, in file order; never throws (a key that is not a plain name is
  /// an error naming this mapping).
  Result<std::vector<std::string>> keys() const;

  /// Rejects keys not in `allowed` (catches typos such as `kp_v_per_dge`).
  Result<void> allow_only(std::initializer_list<std::string_view> allowed) const;

  /// "file: path.key: message" for errors found by the caller (cross-field checks).
  Error error_at(std::string_view key, const std::string& message) const;

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  const YAML::Node& yaml() const { return node_; }

 private:
  std::string key_path(std::string_view key) const;
  Result<YAML::Node> scalar(std::string_view key) const;

  YAML::Node node_;
  std::string file_;
  std::string path_;
};

}  // namespace mrac::config
