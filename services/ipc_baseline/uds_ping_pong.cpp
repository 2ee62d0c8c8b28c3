#include <poll.h>
#include <sched.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <csignal>
#include <cstring>

#include "mrac/common/clock.hpp"
#include "mrac/rt/periodic_clock.hpp"
#include "ping_pong.hpp"

namespace mrac::ipc {

std::string pin_to(int cpu) {
  if (cpu < 0) {
    return "";
  }
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(static_cast<unsigned>(cpu), &set);
  if (sched_setaffinity(0, sizeof(set), &set) != 0) {
    return "CPU affinity " + std::to_string(cpu) + " refused (" + std::strerror(errno) + ")";
  }
  return "";
}

namespace {

[[noreturn]] void echo_forever(int fd, int cpu) {
  (void)pin_to(cpu);
  std::array<std::uint8_t, kPayloadBytes> buffer{};
  while (true) {
    const ssize_t n = recv(fd, buffer.data(), buffer.size(), 0);
    if (n <= 0) {
      _exit(n == 0 ? 0 : 1);
    }
    if (send(fd, buffer.data(), static_cast<std::size_t>(n), 0) < 0) {
      _exit(1);
    }
  }
}

// Reads echoes until the one of round trip `seq` (an older, late one is dropped).
bool await_echo(int fd, std::uint64_t seq, std::int64_t give_up_ns,
                std::array<std::uint8_t, kPayloadBytes>& buffer) {
  while (true) {
    const std::int64_t left_ns = give_up_ns - monotonic_ns();
    pollfd p{fd, POLLIN, 0};
    if (left_ns <= 0 || poll(&p, 1, static_cast<int>(left_ns / 1'000'000) + 1) <= 0) {
      return false;
    }
    if (recv(fd, buffer.data(), buffer.size(), 0) <= 0) {
      return false;
    }
    std::uint64_t echoed = 0;
    std::memcpy(&echoed, buffer.data(), sizeof(echoed));
    if (echoed == seq) {
      return true;
    }
  }
}

}  // namespace

Result<PingPongResult> run_uds(const PingPongConfig& config) {
  std::array<int, 2> fds{};
  if (socketpair(AF_UNIX, SOCK_DGRAM, 0, fds.data()) != 0) {
    return fail(std::string("socketpair: ") + std::strerror(errno));
  }
  const pid_t child = fork();
  if (child < 0) {
    return fail(std::string("fork: ") + std::strerror(errno));
  }
  if (child == 0) {
    close(fds[0]);
    echo_forever(fds[1], config.pong_cpu);
  }
  close(fds[1]);
  (void)pin_to(config.ping_cpu);
  PingPongResult result;
  result.rtt_ns.reserve(config.count);
  std::array<std::uint8_t, kPayloadBytes> buffer{};
  const auto period_ns = static_cast<std::int64_t>(1e9 / config.rate_hz);
  rt::PeriodicClock clock(period_ns, monotonic_ns());
  for (std::uint64_t i = 0; i < config.warmup + config.count; ++i) {
    clock.wait_next();
    std::memcpy(buffer.data(), &i, sizeof(i));
    const std::int64_t t0 = monotonic_ns();
    if (send(fds[0], buffer.data(), buffer.size(), 0) < 0) {
      break;
    }
    if (!await_echo(fds[0], i, t0 + config.timeout_ns, buffer)) {
      result.lost += i >= config.warmup ? 1 : 0;
      continue;
    }
    const std::int64_t rtt = monotonic_ns() - t0;
    if (i >= config.warmup) {
      result.rtt_ns.push_back(rtt);
    }
  }
  close(fds[0]);
  kill(child, SIGTERM);
  waitpid(child, nullptr, 0);
  return result;
}

}  // namespace mrac::ipc
