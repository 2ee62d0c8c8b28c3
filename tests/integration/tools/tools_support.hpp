#pragma once
// Small helpers shared by the operator-tool tests.
#include <signal.h>
#include <sys/types.h>

#include <cerrno>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "process.hpp"

namespace mrac::test {

inline const std::string kBin = MRAC_BIN_DIR;

inline void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::trunc) << text;
}

/// Polls `condition` every 20 ms for at most `timeout`.
inline bool wait_until(const std::function<bool()>& condition, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!condition()) {
    if (std::chrono::steady_clock::now() >= end) {
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

/// Every "standin pid=N" in a stand-in's log, in order.
inline std::vector<pid_t> standin_pids(const std::string& log_path) {
  const std::string text = read_file(log_path);
  static const std::regex kPid("standin pid=([0-9]+)");
  std::vector<pid_t> pids;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), kPid); it != std::sregex_iterator();
       ++it) {
    pids.push_back(static_cast<pid_t>(std::stol((*it)[1].str())));
  }
  return pids;
}

/// True when no process has this PID any more.
inline bool process_gone(pid_t pid) { return ::kill(pid, 0) != 0 && errno == ESRCH; }

inline bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

/// A fresh, empty scratch folder.
inline std::string fresh_dir(const std::string& name) {
  const std::string dir = scratch_dir(name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace mrac::test
