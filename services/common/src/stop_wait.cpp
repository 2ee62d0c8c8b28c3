#include "mrac/service/stop_wait.hpp"

#include <pthread.h>

#include <cerrno>
#include <csignal>
#include <ctime>

#include "mrac/service/signals.hpp"

namespace mrac::service {
namespace {

sigset_t stop_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}

}  // namespace

void block_stop_signals() {
  const sigset_t set = stop_signals();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

void sleep_until_stop_or(std::chrono::steady_clock::time_point deadline) {
  const sigset_t set = stop_signals();
  for (;;) {
    const auto left = deadline - std::chrono::steady_clock::now();
    if (left <= std::chrono::steady_clock::duration::zero()) {
      return;
    }
    const auto left_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(left).count();
    const timespec timeout{.tv_sec = static_cast<time_t>(left_ns / 1'000'000'000),
                           .tv_nsec = static_cast<long>(left_ns % 1'000'000'000)};
    if (sigtimedwait(&set, nullptr, &timeout) > 0) {
      request_stop();
      return;
    }
    if (errno != EINTR) {
      return;  // EAGAIN: the deadline passed
    }
  }
}

}  // namespace mrac::service
