#include "spawn.hpp"

#include <fcntl.h>
#include <sched.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>

namespace mrac::launcher {
namespace {

// The child writes "W<text>\n" (warning) or "E<text>\n" (exec failed) to the report pipe
// and to its own log. Only write(2) and snprintf after fork: the launcher is single-threaded.
void report(int pipe_fd, char kind, const char* text) {
  char line[512];
  const int n = std::snprintf(line, sizeof line, "%c%s\n", kind, text);
  if (n > 0) {
    const auto size = static_cast<std::size_t>(std::min(n, static_cast<int>(sizeof line) - 1));
    (void)!write(pipe_fd, line, size);
    (void)!write(STDERR_FILENO, "mrac-launch: ", 13);
    (void)!write(STDERR_FILENO, line + 1, size - 1);
  }
}

[[noreturn]] void run_child(const SpawnRequest& request, char* const* argv, int log_fd,
                            int report_fd, pid_t launcher_pid) {
  setpgid(0, 0);  // the launcher forwards signals; a terminal's ^C reaches only the launcher
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (getppid() != launcher_pid) {
    _exit(1);  // the launcher died before prctl took effect
  }
  std::signal(SIGPIPE, SIG_DFL);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  sigset_t none;
  sigemptyset(&none);
  sigprocmask(SIG_SETMASK, &none, nullptr);

  const int null_fd = open("/dev/null", O_RDONLY);
  if (null_fd >= 0) {
    dup2(null_fd, STDIN_FILENO);
    close(null_fd);
  }
  dup2(log_fd, STDOUT_FILENO);
  dup2(log_fd, STDERR_FILENO);
  close(log_fd);

  char text[400];
  std::snprintf(text, sizeof text, "--- mrac-launch: %s start %d, pid %d: %s ---\n",
                request.name.c_str(), request.start_number, static_cast<int>(getpid()),
                request.exec.c_str());
  (void)!write(STDOUT_FILENO, text, std::strlen(text));

  if (!request.cpus.empty()) {
    cpu_set_t set;
    CPU_ZERO(&set);
    for (const int cpu : request.cpus) {
      if (cpu >= 0 && cpu < CPU_SETSIZE) {
        CPU_SET(static_cast<std::size_t>(cpu), &set);
      }
    }
    if (sched_setaffinity(0, sizeof set, &set) != 0) {
      std::snprintf(text, sizeof text, "%s: CPU affinity refused (%s); running unpinned",
                    request.name.c_str(), std::strerror(errno));
      report(report_fd, 'W', text);
    }
  }
  if (request.priority > 0) {
    sched_param param{};
    param.sched_priority = request.priority;
    if (sched_setscheduler(0, SCHED_FIFO, &param) != 0) {
      std::snprintf(text, sizeof text,
                    "%s: SCHED_FIFO priority %d refused (%s); running with "
                    "normal scheduling",
                    request.name.c_str(), request.priority, std::strerror(errno));
      report(report_fd, 'W', text);
    }
  }
  execv(request.exec.c_str(), argv);
  std::snprintf(text, sizeof text, "cannot exec %s: %s", request.exec.c_str(),
                std::strerror(errno));
  report(report_fd, 'E', text);
  _exit(127);
}

}  // namespace

Result<Spawned> spawn(const SpawnRequest& request) {
  // Everything the child needs is prepared before fork.
  std::vector<std::string> argv_text;
  argv_text.push_back(request.exec);
  argv_text.insert(argv_text.end(), request.args.begin(), request.args.end());
  std::vector<char*> argv;
  for (auto& a : argv_text) {
    argv.push_back(a.data());
  }
  argv.push_back(nullptr);

  const int flags = O_WRONLY | O_CREAT | O_CLOEXEC | (request.truncate_log ? O_TRUNC : O_APPEND);
  const int log_fd = open(request.log_path.c_str(), flags, 0644);
  if (log_fd < 0) {
    return fail("cannot open log file '" + request.log_path + "': " + std::strerror(errno));
  }
  int report_pipe[2];
  if (pipe2(report_pipe, O_CLOEXEC) != 0) {
    close(log_fd);
    return fail(std::string("cannot create a pipe: ") + std::strerror(errno));
  }
  const pid_t launcher_pid = getpid();
  const pid_t pid = fork();
  if (pid < 0) {
    const int error = errno;
    close(log_fd);
    close(report_pipe[0]);
    close(report_pipe[1]);
    return fail("cannot fork for '" + request.name + "': " + std::strerror(error));
  }
  if (pid == 0) {
    close(report_pipe[0]);
    run_child(request, argv.data(), log_fd, report_pipe[1], launcher_pid);
  }
  close(log_fd);
  close(report_pipe[1]);
  Spawned spawned;
  spawned.pid = pid;
  std::string reports;
  char buffer[512];
  while (true) {
    const ssize_t n = read(report_pipe[0], buffer, sizeof buffer);
    if (n > 0) {
      reports.append(buffer, static_cast<std::size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      break;  // EOF: the child exec'd or exited
    }
  }
  close(report_pipe[0]);
  std::size_t start = 0;
  while (start < reports.size()) {
    const std::size_t end = std::min(reports.find('\n', start), reports.size());
    const std::string line = reports.substr(start, end - start);
    if (line.size() > 1 && line[0] == 'W') {
      spawned.warnings.push_back(line.substr(1));
    } else if (line.size() > 1 && line[0] == 'E') {
      spawned.exec_error = line.substr(1);
    }
    start = end + 1;
  }
  return spawned;
}

}  // namespace mrac::launcher
