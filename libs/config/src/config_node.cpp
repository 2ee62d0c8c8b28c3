#include "mrac/config/config_node.hpp"

#include <yaml-cpp/depthguard.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "config_source.hpp"

namespace mrac::config {
namespace {

std::string range_text(double min, double max) {
  std::ostringstream out;
  out << "[" << min << ", " << max << "]";
  return out.str();
}

}  // namespace

Result<ConfigNode> ConfigNode::load_file(const std::string& path) {
  auto text = read_config_file(path);
  if (!text) {
    return std::unexpected(text.error());
  }
  return parse(*text, path);
}

Result<ConfigNode> ConfigNode::parse(const std::string& text, const std::string& source_name) {
  if (text.size() > kMaxConfigFileBytes) {
    return fail(too_big(source_name, "text", text.size()));
  }
  try {
    if (auto keys = check_keys(text, source_name); !keys) {
      return std::unexpected(keys.error());
    }
    YAML::Node root = YAML::Load(text);
    if (!root.IsMap()) {
      return fail(source_name + ": the top level must be a mapping of keys");
    }
    return ConfigNode(root, source_name, "");
  } catch (const YAML::DeepRecursion& e) {
    return fail(source_name + ": invalid YAML at line " + std::to_string(e.mark.line + 1) +
                ": lists or mappings nested more than " + std::to_string(e.depth()) + " deep");
  } catch (const YAML::Exception& e) {
    return fail(source_name + ": invalid YAML at line " + std::to_string(e.mark.line + 1) + ": " +
                e.msg);
  }
}

ConfigNode::ConfigNode(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}

std::string ConfigNode::key_path(std::string_view key) const {
  if (path_.empty()) {
    return std::string(key);
  }
  return path_ + "." + std::string(key);
}

Error ConfigNode::error_at(std::string_view key, const std::string& message) const {
  const std::string where = key.empty() ? path_ : key_path(key);
  return Error{file_ + ": " + (where.empty() ? std::string("<top>") : where) + ": " + message};
}

bool ConfigNode::has(std::string_view key) const {
  return node_.IsMap() && node_[std::string(key)].IsDefined() && !node_[std::string(key)].IsNull();
}

Result<YAML::Node> ConfigNode::scalar(std::string_view key) const {
  if (!has(key)) {
    return std::unexpected(error_at(key, "missing required key"));
  }
  YAML::Node value = node_[std::string(key)];
  if (!value.IsScalar()) {
    return std::unexpected(error_at(key, "must be a single value, not a list or mapping"));
  }
  return value;
}

Result<double> ConfigNode::number(std::string_view key, double min, double max) const {
  auto value = scalar(key);
  if (!value) {
    return std::unexpected(value.error());
  }
  double parsed = 0.0;
  const std::string text = value->Scalar();
  if (!YAML::convert<double>::decode(*value, parsed)) {
    return std::unexpected(error_at(key, "'" + text + "' is not a number"));
  }
  if (!std::isfinite(parsed)) {
    return std::unexpected(error_at(key, "'" + text + "' is not a finite number"));
  }
  if (parsed < min || parsed > max) {
    return std::unexpected(error_at(key, text + " is out of range " + range_text(min, max)));
  }
  return parsed;
}

Result<double> ConfigNode::number_or(std::string_view key, double fallback, double min,
                                     double max) const {
  if (!has(key)) {
    return fallback;
  }
  return number(key, min, max);
}

Result<std::int64_t> ConfigNode::integer(std::string_view key, std::int64_t min,
                                         std::int64_t max) const {
  auto value = scalar(key);
  if (!value) {
    return std::unexpected(value.error());
  }
  std::int64_t parsed = 0;
  const std::string text = value->Scalar();
  if (!YAML::convert<std::int64_t>::decode(*value, parsed)) {
    return std::unexpected(error_at(key, "'" + text + "' is not a whole number"));
  }
  if (parsed < min || parsed > max) {
    return std::unexpected(error_at(
        key, text + " is out of range [" + std::to_string(min) + ", " + std::to_string(max) + "]"));
  }
  return parsed;
}

Result<std::int64_t> ConfigNode::integer_or(std::string_view key, std::int64_t fallback,
                                            std::int64_t min, std::int64_t max) const {
  if (!has(key)) {
    return fallback;
  }
  return integer(key, min, max);
}

Result<bool> ConfigNode::boolean(std::string_view key) const {
  auto value = scalar(key);
  if (!value) {
    return std::unexpected(value.error());
  }
  bool parsed = false;
  if (!YAML::convert<bool>::decode(*value, parsed)) {
    return std::unexpected(error_at(key, "'" + value->Scalar() + "' is not true or false"));
  }
  return parsed;
}

Result<bool> ConfigNode::boolean_or(std::string_view key, bool fallback) const {
  if (!has(key)) {
    return fallback;
  }
  return boolean(key);
}

Result<std::string> ConfigNode::string(std::string_view key) const {
  auto value = scalar(key);
  if (!value) {
    return std::unexpected(value.error());
  }
  return value->Scalar();
}

Result<std::string> ConfigNode::string_or(std::string_view key, const std::string& fallback) const {
  if (!has(key)) {
    return fallback;
  }
  return string(key);
}

Result<std::string> ConfigNode::choice(std::string_view key,
                                       std::initializer_list<std::string_view> allowed) const {
  auto value = string(key);
  if (!value) {
    return value;
  }
  if (std::find(allowed.begin(), allowed.end(), *value) != allowed.end()) {
    return value;
  }
  std::string list;
  for (auto a : allowed) {
    list += (list.empty() ? "" : ", ") + std::string(a);
  }
  return std::unexpected(error_at(key, "'" + *value + "' is not one of: " + list));
}

Result<std::vector<double>> ConfigNode::numbers(std::string_view key, std::size_t count, double min,
                                                double max) const {
  if (!has(key)) {
    return std::unexpected(error_at(key, "missing required key"));
  }
  const YAML::Node seq = node_[std::string(key)];
  if (!seq.IsSequence()) {
    return std::unexpected(error_at(key, "must be a list of numbers"));
  }
  if (count != 0 && seq.size() != count) {
    return std::unexpected(error_at(key, "must have exactly " + std::to_string(count) +
                                             " numbers, not " + std::to_string(seq.size())));
  }
  std::vector<double> out;
  out.reserve(seq.size());
  for (std::size_t i = 0; i < seq.size(); ++i) {
    const std::string item = std::string(key) + "[" + std::to_string(i) + "]";
    double parsed = 0.0;
    if (!seq[i].IsScalar()) {
      return std::unexpected(error_at(item, "must be a number, not a list or mapping"));
    }
    if (!YAML::convert<double>::decode(seq[i], parsed)) {
      return std::unexpected(error_at(item, "'" + seq[i].Scalar() + "' is not a number"));
    }
    if (!std::isfinite(parsed)) {
      return std::unexpected(error_at(item, "'" + seq[i].Scalar() + "' is not a finite number"));
    }
    if (parsed < min || parsed > max) {
      return std::unexpected(
          error_at(item, seq[i].Scalar() + " is out of range " + range_text(min, max)));
    }
    out.push_back(parsed);
  }
  return out;
}

Result<ConfigNode> ConfigNode::child(std::string_view key) const {
  if (!has(key)) {
    return std::unexpected(error_at(key, "missing required section"));
  }
  YAML::Node value = node_[std::string(key)];
  if (!value.IsMap()) {
    return std::unexpected(error_at(key, "must be a mapping of keys"));
  }
  return ConfigNode(value, file_, key_path(key));
}

Result<std::vector<ConfigNode>> ConfigNode::list(std::string_view key) const {
  if (!has(key)) {
    return std::unexpected(error_at(key, "missing required list"));
  }
  YAML::Node value = node_[std::string(key)];
  if (!value.IsSequence()) {
    return std::unexpected(error_at(key, "must be a list"));
  }
  std::vector<ConfigNode> out;
  for (std::size_t i = 0; i < value.size(); ++i) {
    out.emplace_back(value[i], file_, key_path(key) + "[" + std::to_string(i) + "]");
  }
  return out;
}

Result<std::vector<std::string>> ConfigNode::keys() const {
  std::vector<std::string> out;
  if (!node_.IsMap()) {
    return out;
  }
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) {
      return std::unexpected(error_at("", "a key must be a plain name, not a list or mapping"));
    }
    out.push_back(kv.first.Scalar());
  }
  return out;
}

Result<void> ConfigNode::allow_only(std::initializer_list<std::string_view> allowed) const {
  if (!node_.IsMap()) {
    return std::unexpected(error_at("", "must be a mapping of keys"));
  }
  auto keys_found = keys();
  if (!keys_found) {
    return std::unexpected(keys_found.error());
  }
  for (const auto& key : *keys_found) {
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::string list;
      for (auto a : allowed) {
        list += (list.empty() ? "" : ", ") + std::string(a);
      }
      return std::unexpected(error_at(key, "unknown key (allowed: " + list + ")"));
    }
  }
  return {};
}

}  // namespace mrac::config
