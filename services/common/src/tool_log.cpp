#include "mrac/service/tool_log.hpp"

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <system_error>
#include <thread>

namespace mrac::service {
namespace {

// stderr (fd 2) is the write end of a pipe; this thread copies what arrives to the original
// stderr and to the file. At exit, fd 2 is the original again and the thread drains the pipe.
struct StderrTee {
  int original_fd = -1;
  int file_fd = -1;
  int pipe_fd = -1;
  std::atomic<bool> stopping{false};
  std::thread copier;
};

StderrTee* g_tee = nullptr;  // set once, before any other thread writes to stderr

bool write_all(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0 && errno == EINTR) {
      continue;
    }
    if (n <= 0) {
      return false;
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

void copy_until_done(StderrTee& tee) {
  char buffer[4096];
  constexpr int kPollMs = 50;
  for (;;) {
    pollfd p{tee.pipe_fd, POLLIN, 0};
    const int ready = ::poll(&p, 1, kPollMs);
    if (ready < 0 && errno == EINTR) {
      continue;
    }
    if (ready == 0) {
      if (tee.stopping.load()) {
        return;  // drained (a child that still holds the pipe does not hold up the exit)
      }
      continue;
    }
    const ssize_t n = ::read(tee.pipe_fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) {
      continue;
    }
    if (n <= 0) {
      return;  // every writer closed it
    }
    write_all(tee.original_fd, buffer, static_cast<std::size_t>(n));
    write_all(tee.file_fd, buffer, static_cast<std::size_t>(n));
  }
}

void stop_tee() {
  StderrTee& tee = *g_tee;
  std::fflush(stderr);
  ::dup2(tee.original_fd, STDERR_FILENO);  // closes this process's write end of the pipe
  tee.stopping.store(true);
  tee.copier.join();
  ::close(tee.file_fd);
}

}  // namespace

void add_log_file_option(CLI::App& app, std::string& log_file) {
  app.add_option("--log-file", log_file, "Also write everything printed to stderr to this file")
      ->type_name("FILE");
}

int start_tool_log(const std::string& program, const std::string& log_file) {
  if (log_file.empty() || g_tee != nullptr) {
    return -1;
  }
  const auto refuse = [&](const std::string& why) {
    std::fprintf(stderr, "%s: cannot open log file '%s': %s\n", program.c_str(), log_file.c_str(),
                 why.c_str());
    return 1;
  };
  std::error_code ec;
  if (const auto parent = std::filesystem::path(log_file).parent_path(); !parent.empty()) {
    std::filesystem::create_directories(parent, ec);
    if (ec) {
      return refuse(ec.message());
    }
  }
  const int file_fd = ::open(log_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (file_fd < 0) {
    return refuse(std::strerror(errno));
  }
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    const std::string why = std::strerror(errno);
    ::close(file_fd);
    return refuse(why);
  }
  auto* tee = new StderrTee;  // lives until exit: the atexit handler uses it
  tee->file_fd = file_fd;
  tee->pipe_fd = fds[0];
  tee->original_fd = ::fcntl(STDERR_FILENO, F_DUPFD_CLOEXEC, 3);
  std::fflush(stderr);
  ::dup2(fds[1], STDERR_FILENO);  // fd 2 (not close-on-exec): children write here too
  ::close(fds[1]);
  tee->copier = std::thread([tee] { copy_until_done(*tee); });
  g_tee = tee;
  std::atexit(stop_tee);
  return -1;
}

int init_tool_logging(const std::string& program, const CommonOptions& options) {
  if (const int code = start_tool_log(program, options.log_file); code >= 0) {
    return code;
  }
  CommonOptions stderr_only = options;
  stderr_only.log_file.clear();  // the copy of stderr already reaches the file
  return init_logging(program, stderr_only);
}

}  // namespace mrac::service
