#include "config_source.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/mark.h>
#include <yaml-cpp/parser.h>

#include <cerrno>
#include <cstring>
#include <map>
#include <optional>
#include <sstream>
#include <vector>

namespace mrac::config {
namespace {

const char* file_kind(mode_t mode) {
  if (S_ISDIR(mode)) {
    return "a directory";
  }
  if (S_ISFIFO(mode)) {
    return "a FIFO";
  }
  if (S_ISCHR(mode)) {
    return "a character device";
  }
  if (S_ISBLK(mode)) {
    return "a block device";
  }
  if (S_ISSOCK(mode)) {
    return "a socket";
  }
  return "a special file";
}

// Follows the parser's events (aliases are not expanded) and keeps the first key that yaml-cpp
// would throw on later (a list, a mapping, empty or an alias) or keep silently (the first of
// two equal keys in one mapping). The parse goes on to the end, so that a syntax error, which
// can look like a complex key in an unclosed flow list, is reported as one.
class KeyCheck final : public YAML::EventHandler {
 public:
  explicit KeyCheck(const std::string& source) : source_(source) {}

  const std::optional<std::string>& error() const { return error_; }

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override {
    leaf(mark, "a key must not be empty");
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override {
    leaf(mark, "a key must not be an alias");
  }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                const std::string& value) override {
    if (error_) {
      return;
    }
    if (Level* map = key_level()) {
      const int line = mark.line + 1;
      const auto [first, inserted] = map->key_lines.emplace(value, line);
      if (!inserted) {
        error_ = source_ + ": " + join(map->path, value) + ": duplicate key (line " +
                 std::to_string(line) + "; first at line " + std::to_string(first->second) + ")";
        return;
      }
      map->key = value;
      map->expect_key = false;
      return;
    }
    done();
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    open(mark, false);
  }
  void OnSequenceEnd() override {
    if (!error_) {
      close();
    }
  }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    open(mark, true);
  }
  void OnMapEnd() override {
    if (!error_) {
      close();
    }
  }

 private:
  struct Level {
    bool is_map = false;
    std::string path;
    std::size_t index = 0;   // sequence: the next item
    bool expect_key = true;  // mapping: the next node is a key
    std::string key;         // mapping: the key of the value being read
    std::map<std::string, int> key_lines;
  };

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }
  Level* key_level() {
    return !stack_.empty() && stack_.back().is_map && stack_.back().expect_key ? &stack_.back()
                                                                               : nullptr;
  }
  void bad_key(const YAML::Mark& mark, const std::string& message) {
    const std::string& where = stack_.back().path;
    error_ = source_ + ": " + (where.empty() ? std::string("<top>") : where) + ": line " +
             std::to_string(mark.line + 1) + ": " + message;
  }
  void leaf(const YAML::Mark& mark, const char* as_key) {
    if (error_) {
      return;
    }
    if (key_level()) {
      bad_key(mark, as_key);
      return;
    }
    done();
  }
  void open(const YAML::Mark& mark, bool is_map) {
    if (error_) {
      return;
    }
    if (key_level()) {
      bad_key(mark, "a key must be a plain name, not a list or mapping");
      return;
    }
    std::string path;
    if (!stack_.empty()) {
      const Level& top = stack_.back();
      path =
          top.is_map ? join(top.path, top.key) : top.path + "[" + std::to_string(top.index) + "]";
    }
    Level level;
    level.is_map = is_map;
    level.path = std::move(path);
    stack_.push_back(std::move(level));
  }
  void close() {
    stack_.pop_back();
    done();
  }
  // The current node is complete: its parent expects the next key or item.
  void done() {
    if (stack_.empty()) {
      return;
    }
    Level& top = stack_.back();
    if (top.is_map) {
      top.expect_key = true;
    } else {
      ++top.index;
    }
  }

  const std::string& source_;
  std::vector<Level> stack_;
  std::optional<std::string> error_;
};

}  // namespace

std::string too_big(const std::string& source, const char* what, std::size_t bytes) {
  return source + ": the " + what + " is " + std::to_string(bytes) + " bytes, over the limit of " +
         std::to_string(kMaxConfigFileBytes) + " bytes";
}

// O_NONBLOCK and fstat() cover a file swapped for a FIFO between stat() and open().
Result<std::string> read_config_file(const std::string& path) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) {
    return fail(path + ": cannot open the file (missing or unreadable): " + std::strerror(errno));
  }
  if (!S_ISREG(info.st_mode)) {
    return fail(path + ": is " + file_kind(info.st_mode) + ", not a regular file");
  }
  if (static_cast<std::uintmax_t>(info.st_size) > kMaxConfigFileBytes) {
    return fail(too_big(path, "file", static_cast<std::size_t>(info.st_size)));
  }
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    return fail(path + ": cannot open the file (missing or unreadable): " + std::strerror(errno));
  }
  std::string text;
  Result<std::string> result = fail(path + ": is not a regular file");
  if (::fstat(fd, &info) == 0 && S_ISREG(info.st_mode)) {
    text.resize(kMaxConfigFileBytes + 1);  // one byte more shows a file that grew
    std::size_t size = 0;
    ssize_t got = 1;
    while (size < text.size() && got != 0) {
      got = ::read(fd, text.data() + size, text.size() - size);
      if (got < 0 && errno != EINTR) {
        break;
      }
      size += got > 0 ? static_cast<std::size_t>(got) : 0;
    }
    text.resize(size);
    if (got < 0) {
      result = fail(path + ": cannot read the file: " + std::strerror(errno));
    } else if (size > kMaxConfigFileBytes) {
      result = fail(too_big(path, "file", size));
    } else {
      result = std::move(text);
    }
  }
  ::close(fd);
  return result;
}

Result<void> check_keys(const std::string& text, const std::string& source) {
  std::istringstream stream(text);
  YAML::Parser parser(stream);
  KeyCheck check(source);
  parser.HandleNextDocument(check);
  if (check.error()) {
    return fail(*check.error());
  }
  return {};
}

}  // namespace mrac::config
