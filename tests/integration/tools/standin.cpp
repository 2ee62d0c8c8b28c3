// Stand-in child for the launcher tests: prints its pid, argv, CPU affinity and scheduling
// policy, then sleeps until --exit-after elapses (exit --exit-code) or SIGTERM arrives
// (exit 0, or keeps running with --ignore-term).
//   tools_standin [--exit-after S] [--exit-code N] [--ignore-term] [other args are echoed]
#include <sched.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

namespace {

std::atomic<int> g_signal{0};

void on_signal(int signal_number) { g_signal.store(signal_number); }

}  // namespace

int main(int argc, char** argv) {
  double exit_after_s = -1.0;
  int exit_code = 0;
  bool ignore_term = false;
  std::string echoed;
  for (int i = 1; i < argc; ++i) {
    echoed += (i == 1 ? "" : " ") + std::string(argv[i]);
  }
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--exit-after" && i + 1 < argc) {
      exit_after_s = std::atof(argv[++i]);
    } else if (arg == "--exit-code" && i + 1 < argc) {
      exit_code = std::atoi(argv[++i]);
    } else if (arg == "--ignore-term") {
      ignore_term = true;
    }
  }
  cpu_set_t set;
  std::string cpus;
  if (sched_getaffinity(0, sizeof set, &set) == 0) {
    for (std::size_t cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
      if (CPU_ISSET(cpu, &set)) {
        cpus += (cpus.empty() ? "" : ",") + std::to_string(cpu);
      }
    }
  }
  const int policy = sched_getscheduler(0);
  std::printf("standin pid=%d argv=%s\nstandin affinity=%s policy=%s\n", static_cast<int>(getpid()),
              echoed.c_str(), cpus.c_str(), policy == SCHED_FIFO ? "fifo" : "other");
  std::fflush(stdout);

  struct sigaction action {};
  action.sa_handler = ignore_term ? SIG_IGN : on_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGTERM, &action, nullptr);
  sigaction(SIGINT, &action, nullptr);

  const auto start = std::chrono::steady_clock::now();
  while (g_signal.load() == 0) {
    if (exit_after_s >= 0.0 &&
        std::chrono::steady_clock::now() - start >= std::chrono::duration<double>(exit_after_s)) {
      std::printf("standin exits %d\n", exit_code);
      return exit_code;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::printf("standin got signal %d\n", g_signal.load());
  return 0;
}
