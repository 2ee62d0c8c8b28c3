#include "mrac/can/can_bus.hpp"

#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <ctime>
#include <limits>
#include <type_traits>
#include <variant>

#include "mrac/can/bus_uri.hpp"
#include "mrac/can/caneth_bus.hpp"
#include "mrac/can/socketcan_bus.hpp"
#include "socket_wait.hpp"

namespace mrac::can {
namespace {

constexpr std::int64_t kNsPerSecond = 1'000'000'000;

std::int64_t read_clock(clockid_t clock) noexcept {
  timespec now{};
  clock_gettime(clock, &now);
  return static_cast<std::int64_t>(now.tv_sec) * kNsPerSecond + now.tv_nsec;
}

}  // namespace

std::string_view to_string(BusStatus status) noexcept {
  switch (status) {
    case BusStatus::kOk:
      return "ok";
    case BusStatus::kTimeout:
      return "timeout";
    case BusStatus::kError:
      return "error";
  }
  return "unknown";
}

std::int64_t monotonic_now_ns() noexcept { return read_clock(CLOCK_MONOTONIC); }

std::int64_t wall_now_ns() noexcept { return read_clock(CLOCK_REALTIME); }

Result<std::unique_ptr<CanBus>> open_bus(std::string_view uri) {
  auto parsed = parse_bus_uri(uri);
  if (!parsed) {
    return std::unexpected(parsed.error());
  }
  return std::visit(
      [uri](const auto& endpoint) -> Result<std::unique_ptr<CanBus>> {
        using Endpoint = std::decay_t<decltype(endpoint)>;
        if constexpr (std::is_same_v<Endpoint, SocketCanUri>) {
          return open_socketcan(endpoint.ifname);
        } else {
          return open_caneth(endpoint, uri);
        }
      },
      *parsed);
}

namespace detail {

std::int64_t deadline_after(std::chrono::nanoseconds timeout) noexcept {
  const std::int64_t now = monotonic_now_ns();
  const std::int64_t wait = timeout.count() < 0 ? 0 : timeout.count();
  if (wait > std::numeric_limits<std::int64_t>::max() - now) {
    return std::numeric_limits<std::int64_t>::max();
  }
  return now + wait;
}

WaitResult wait_readable(int fd, std::int64_t deadline_ns) noexcept {
  pollfd entry{.fd = fd, .events = POLLIN, .revents = 0};
  while (true) {
    const std::int64_t left_ns = deadline_ns - monotonic_now_ns();
    if (left_ns <= 0) {
      return WaitResult::kTimeout;
    }
    const timespec left{.tv_sec = static_cast<time_t>(left_ns / kNsPerSecond),
                        .tv_nsec = static_cast<long>(left_ns % kNsPerSecond)};
    const int ready = ppoll(&entry, 1, &left, nullptr);
    if (ready > 0) {
      return (entry.revents & (POLLIN | POLLERR)) != 0 ? WaitResult::kReadable : WaitResult::kError;
    }
    if (ready < 0 && errno != EINTR) {
      return WaitResult::kError;
    }
  }
}

UniqueFd& UniqueFd::operator=(UniqueFd&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) {
      ::close(fd_);
    }
    fd_ = other.release();
  }
  return *this;
}

UniqueFd::~UniqueFd() {
  if (fd_ >= 0) {
    ::close(fd_);
  }
}

}  // namespace detail
}  // namespace mrac::can
