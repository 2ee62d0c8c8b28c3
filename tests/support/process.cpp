#include "process.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

namespace mrac::test {

namespace {

// fork + execv with stdout on `out_path` and stderr on `err_path` (the same file when the
// paths are equal), opened with `flags`.
pid_t spawn(const std::vector<std::string>& argv, const std::string& out_path,
            const std::string& err_path, int flags) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int out = open(out_path.c_str(), O_WRONLY | O_CREAT | flags, 0644);
    const int err = err_path == out_path ? out
                                         : open(err_path.c_str(), O_WRONLY | O_CREAT | flags, 0644);
    if (out >= 0) {
      dup2(out, STDOUT_FILENO);
    }
    if (err >= 0) {
      dup2(err, STDERR_FILENO);
    }
    std::vector<char*> args;
    for (const auto& a : argv) {
      args.push_back(const_cast<char*>(a.c_str()));  // NOLINT: execv's signature
    }
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  return pid;
}

}  // namespace

ChildProcess ChildProcess::start(const std::vector<std::string>& argv,
                                 const std::string& log_path) {
  return ChildProcess(spawn(argv, log_path, log_path, O_APPEND));
}

ChildProcess ChildProcess::start_split(const std::vector<std::string>& argv,
                                       const std::string& out_path, const std::string& err_path) {
  return ChildProcess(spawn(argv, out_path, err_path, O_TRUNC));
}

ChildProcess::ChildProcess(ChildProcess&& other) noexcept
    : pid_(other.pid_), exit_code_(other.exit_code_) {
  other.pid_ = -1;
}

ChildProcess::~ChildProcess() {
  if (pid_ > 0 && !exit_code_) {
    ::kill(pid_, SIGKILL);
    int status = 0;
    waitpid(pid_, &status, 0);
  }
}

std::optional<int> ChildProcess::wait_for(std::chrono::milliseconds timeout) {
  if (exit_code_) {
    return exit_code_;
  }
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    int status = 0;
    const pid_t r = waitpid(pid_, &status, WNOHANG);
    if (r == pid_) {
      exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      return exit_code_;
    }
    if (std::chrono::steady_clock::now() >= deadline) {
      return std::nullopt;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

void ChildProcess::signal(int signal_number) const {
  if (pid_ > 0 && !exit_code_) {
    ::kill(pid_, signal_number);
  }
}

int ChildProcess::stop(std::chrono::milliseconds grace) {
  signal(SIGTERM);
  if (auto code = wait_for(grace)) {
    return *code;
  }
  signal(SIGKILL);
  return wait_for(std::chrono::milliseconds(5000)).value_or(-1);
}

bool ChildProcess::running() { return !wait_for(std::chrono::milliseconds(0)).has_value(); }

RunResult run(const std::vector<std::string>& argv, std::chrono::milliseconds timeout,
              const std::string& log_path) {
  std::filesystem::remove(log_path);
  auto child = ChildProcess::start(argv, log_path);
  RunResult result;
  auto code = child.wait_for(timeout);
  result.exit_code = code ? *code : child.stop();
  result.output = read_file(log_path);
  return result;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string bin_path(const std::string& name) { return std::string(MRAC_BIN_DIR) + "/" + name; }

RunResult run_tool(const std::string& name, std::vector<std::string> args, unsigned domain,
                   const std::string& log_dir, std::chrono::milliseconds timeout) {
  std::vector<std::string> argv = {bin_path(name)};
  argv.insert(argv.end(), args.begin(), args.end());
  argv.push_back("--domain");
  argv.push_back(std::to_string(domain));
  return run(argv, timeout, log_dir + "/" + name + ".log");
}

std::vector<std::string> launch_argv(const std::string& launch_file, unsigned domain,
                                     const std::string& out, unsigned port,
                                     const std::string& robot,
                                     const std::vector<std::string>& extra) {
  std::vector<std::string> argv = {bin_path("mrac-launch"),
                                   launch_file,
                                   "--domain",
                                   std::to_string(domain),
                                   "--out",
                                   out,
                                   "--set",
                                   "can_port_sim=" + std::to_string(port),
                                   "--set",
                                   "can_port_gw=" + std::to_string(port + 1),
                                   "--set",
                                   "robot=" + robot,
                                   "--root",
                                   MRAC_SOURCE_DIR};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return argv;
}

std::string scratch_dir(const std::string& test_name) {
  // Fresh for every run, so that logs of earlier runs never mix in.
  const auto dir = std::filesystem::path(MRAC_BIN_DIR).parent_path() / "test-out" / test_name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

unsigned test_domain_id(unsigned salt) {
  // Spread over 100-199 by PID so parallel ctest processes rarely collide.
  return 100U + (static_cast<unsigned>(getpid()) * 7U + salt) % 100U;
}

}  // namespace mrac::test
