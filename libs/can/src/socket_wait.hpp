#pragma once
// Internal: waiting for a socket with a nanosecond deadline, and closing it.
#include <chrono>
#include <cstdint>

namespace mrac::can::detail {

enum class WaitResult : std::uint8_t { kReadable, kTimeout, kError };

/// Blocks in ppoll(2) until `fd` is readable or CLOCK_MONOTONIC passes `deadline_ns`.
WaitResult wait_readable(int fd, std::int64_t deadline_ns) noexcept;

/// `now + timeout`, saturating; a negative timeout counts as 0.
std::int64_t deadline_after(std::chrono::nanoseconds timeout) noexcept;

/// Owns a file descriptor.
class UniqueFd {
 public:
  explicit UniqueFd(int fd = -1) noexcept : fd_(fd) {}
  UniqueFd(UniqueFd&& other) noexcept : fd_(other.release()) {}
  UniqueFd& operator=(UniqueFd&& other) noexcept;
  UniqueFd(const UniqueFd&) = delete;
  UniqueFd& operator=(const UniqueFd&) = delete;
  ~UniqueFd();

  int get() const noexcept { return fd_; }
  int release() noexcept {
    const int fd = fd_;
    fd_ = -1;
    return fd;
  }

 private:
  int fd_;
};

}  // namespace mrac::can::detail
