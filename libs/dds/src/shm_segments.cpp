// Fast DDS's SHM files of dead participants (the rule of `fastdds shm clean`, with an age
// guard): shm_segments.hpp.
#include "mrac/dds/shm_segments.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>
#include <string_view>
#include <utility>

namespace mrac::dds {
namespace {

constexpr std::string_view kPrefix = "fastrtps_";
constexpr std::string_view kPortPrefix = "fastrtps_port";

bool ends_with(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

bool is_hex16(std::string_view s) {
  if (s.size() != 16) {
    return false;
  }
  for (const char c : s) {
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) {
      return false;
    }
  }
  return true;
}

bool is_digits(std::string_view s) {
  if (s.empty() || s.size() > 5) {
    return false;
  }
  for (const char c : s) {
    if (c < '0' || c > '9') {
      return false;
    }
  }
  return true;
}

enum class Kind { kNone, kSegment, kPort };

/// What a lock file name `fastrtps_<16 hex>_el`, `fastrtps_port<N>_el` / `_sl` locks.
Kind lock_kind(std::string_view name) {
  if (!(ends_with(name, "_el") || ends_with(name, "_sl")) || !name.starts_with(kPrefix)) {
    return Kind::kNone;
  }
  const std::string_view base = name.substr(0, name.size() - 3);
  if (base.starts_with(kPortPrefix) && is_digits(base.substr(kPortPrefix.size()))) {
    return Kind::kPort;
  }
  if (ends_with(name, "_el") && is_hex16(base.substr(kPrefix.size()))) {
    return Kind::kSegment;
  }
  return Kind::kNone;
}

/// An open lock file that we hold exclusively (its owner is dead), closed on destruction.
class HeldLock {
 public:
  explicit HeldLock(const std::string& path) : fd_(::open(path.c_str(), O_RDWR | O_CLOEXEC)) {
    if (fd_ >= 0 && ::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      fd_ = -1;
    }
  }
  HeldLock(const HeldLock&) = delete;
  HeldLock& operator=(const HeldLock&) = delete;
  ~HeldLock() {
    if (fd_ >= 0) {
      ::close(fd_);
    }
  }
  bool held() const { return fd_ >= 0; }

 private:
  int fd_;
};

bool older_than(const std::string& path, std::chrono::seconds min_age) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    return false;
  }
  return std::time(nullptr) - st.st_mtime >= min_age.count();
}

}  // namespace

std::vector<std::string> shm_files_of_lock(const std::string& lock_path) {
  const std::filesystem::path lock(lock_path);
  const std::string name = lock.filename().string();
  const Kind kind = lock_kind(name);
  if (kind == Kind::kNone) {
    return {};
  }
  const std::string base = name.substr(0, name.size() - 3);
  const auto dir = lock.parent_path();
  std::vector<std::string> files = {(dir / base).string(), (dir / (base + "_el")).string()};
  if (kind == Kind::kPort) {
    files.push_back((dir / (base + "_sl")).string());
    files.push_back((dir / ("sem." + base + "_mutex")).string());
  }
  return files;
}

Result<ShmCleanResult> remove_dead_shm_segments(const std::string& dir,
                                                std::chrono::seconds min_age) {
  std::error_code error;
  std::filesystem::directory_iterator it(dir, error);
  if (error) {
    return fail("shared-memory folder " + dir + ": " + error.message());
  }
  // One entry per segment or port, by its lock files: a port is dead only when neither its
  // `_el` nor its `_sl` lock is held.
  std::set<std::string> bases;
  for (const auto& entry : it) {
    const std::string name = entry.path().filename().string();
    if (lock_kind(name) != Kind::kNone) {
      bases.insert(name.substr(0, name.size() - 3));
    }
  }
  ShmCleanResult result;
  for (const auto& base : bases) {
    const std::string stem = dir + "/" + base;
    const bool port = base.starts_with(kPortPrefix);
    std::vector<std::string> locks;
    for (const char* suffix : {"_el", "_sl"}) {
      if (std::filesystem::exists(stem + suffix, error)) {
        locks.push_back(stem + suffix);
      }
    }
    bool dead = !locks.empty();
    for (const auto& l : locks) {
      dead = dead && older_than(l, min_age);
    }
    std::vector<std::unique_ptr<HeldLock>> held;
    for (const auto& l : locks) {
      if (!dead) {
        break;
      }
      held.push_back(std::make_unique<HeldLock>(l));
      dead = held.back()->held();
    }
    if (!dead) {
      ++result.in_use;
      continue;
    }
    // Still holding the locks: a participant that starts now cannot take them meanwhile.
    for (const auto& f : shm_files_of_lock(locks.front())) {
      std::filesystem::remove(f, error);
    }
    ++(port ? result.ports_removed : result.segments_removed);
  }
  return result;
}

std::vector<std::string> shm_lock_files_held_by(pid_t pid, const std::string& dir) {
  // /proc/locks: "1: FLOCK  ADVISORY  WRITE 1234 00:1a:5678 0 EOF" (dev major:minor in hex,
  // inode in decimal); waiters have "->" after the number.
  std::set<std::pair<unsigned long, unsigned long>> held;  // (dev, inode)
  std::ifstream locks("/proc/locks");
  std::string line;
  while (std::getline(locks, line)) {
    std::istringstream in(line);
    std::string number, type, advisory, mode, owner, device;
    in >> number >> type;
    if (type == "->") {
      continue;
    }
    in >> advisory >> mode >> owner >> device;
    if (type != "FLOCK" || owner != std::to_string(pid)) {
      continue;
    }
    unsigned major = 0, minor = 0;
    unsigned long inode = 0;
    if (std::sscanf(device.c_str(), "%x:%x:%lu", &major, &minor, &inode) == 3) {
      held.emplace(static_cast<unsigned long>(makedev(major, minor)), inode);
    }
  }
  std::vector<std::string> files;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(dir, error)) {
    const std::string path = entry.path().string();
    struct stat st {};
    if (lock_kind(entry.path().filename().string()) == Kind::kNone ||
        ::stat(path.c_str(), &st) != 0) {
      continue;
    }
    if (held.contains({static_cast<unsigned long>(st.st_dev), st.st_ino})) {
      files.push_back(path);
    }
  }
  return files;
}

}  // namespace mrac::dds
