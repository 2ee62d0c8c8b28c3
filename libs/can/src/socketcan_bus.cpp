#include "mrac/can/socketcan_bus.hpp"

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <string>
#include <system_error>
#include <utility>

#include "bus_counters.hpp"
#include "socket_wait.hpp"

namespace mrac::can {
namespace {

constexpr std::int64_t kNsPerSecond = 1'000'000'000;

std::string errno_text(int error) { return std::system_category().message(error); }

can_frame to_kernel(const CanFrame& frame) noexcept {
  can_frame out{};
  out.can_id = frame.id;
  if (frame.extended) {
    out.can_id |= CAN_EFF_FLAG;
  }
  if (frame.rtr) {
    out.can_id |= CAN_RTR_FLAG;
  }
  out.len = frame.dlc;
  if (!frame.rtr) {
    std::memcpy(out.data, frame.data.data(), frame.dlc);
  }
  return out;
}

CanFrame from_kernel(const can_frame& in) noexcept {
  CanFrame frame;
  frame.error = (in.can_id & CAN_ERR_FLAG) != 0;
  frame.extended = !frame.error && (in.can_id & CAN_EFF_FLAG) != 0;
  frame.rtr = !frame.error && (in.can_id & CAN_RTR_FLAG) != 0;
  frame.id = in.can_id & (frame.error      ? CAN_ERR_MASK
                          : frame.extended ? CAN_EFF_MASK
                                           : CAN_SFF_MASK);
  frame.dlc = in.len;
  if (!frame.rtr) {
    std::memcpy(frame.data.data(), in.data, frame.dlc);
  }
  return frame;
}

class SocketCanBus final : public CanBus {
 public:
  SocketCanBus(detail::UniqueFd fd, std::string uri) : fd_(std::move(fd)), uri_(std::move(uri)) {}

  BusStatus send(const CanFrame& frame) noexcept override {
    if (!is_valid(frame) || frame.error) {
      counters_.invalid_frames.add();
      return BusStatus::kError;
    }
    const can_frame kernel_frame = to_kernel(frame);
    ssize_t written = -1;
    do {
      written = write(fd_.get(), &kernel_frame, sizeof(kernel_frame));
    } while (written < 0 && errno == EINTR);
    if (written != static_cast<ssize_t>(sizeof(kernel_frame))) {
      counters_.send_errors.add();  // ENOBUFS/EAGAIN: the interface's TX queue is full
      return BusStatus::kError;
    }
    counters_.frames_sent.add();
    return BusStatus::kOk;
  }

  BusStatus send_batch(std::span<const CanFrame> frames) noexcept override {
    bool all_sent = true;
    for (const CanFrame& frame : frames) {
      all_sent = send(frame) == BusStatus::kOk && all_sent;
    }
    return all_sent ? BusStatus::kOk : BusStatus::kError;
  }

  BusStatus receive(ReceivedFrame& out, std::chrono::nanoseconds timeout) noexcept override {
    const std::int64_t deadline_ns = detail::deadline_after(timeout);
    while (true) {
      can_frame kernel_frame{};
      iovec buffer{.iov_base = &kernel_frame, .iov_len = sizeof(kernel_frame)};
      msghdr message{};
      message.msg_iov = &buffer;
      message.msg_iovlen = 1;
      message.msg_control = control_.data();
      message.msg_controllen = control_.size();
      const ssize_t received = recvmsg(fd_.get(), &message, MSG_DONTWAIT);
      if (received < 0) {
        if (errno == EINTR) {
          continue;
        }
        if (errno != EAGAIN && errno != EWOULDBLOCK) {
          counters_.receive_errors.add();
          return BusStatus::kError;
        }
        switch (detail::wait_readable(fd_.get(), deadline_ns)) {
          case detail::WaitResult::kReadable:
            continue;
          case detail::WaitResult::kTimeout:
            return BusStatus::kTimeout;
          case detail::WaitResult::kError:
            counters_.receive_errors.add();
            return BusStatus::kError;
        }
      }
      const std::int64_t stamp_ns = read_control(message);
      if (received != static_cast<ssize_t>(sizeof(kernel_frame)) || kernel_frame.len > kMaxDlc) {
        counters_.invalid_frames.add();  // CAN FD or truncated: not classic CAN
        continue;
      }
      out.frame = from_kernel(kernel_frame);
      out.stamp_ns = stamp_ns;
      counters_.frames_received.add();
      if (out.frame.error) {
        counters_.error_frames.add();
      }
      return BusStatus::kOk;
    }
  }

  BusStats stats() const noexcept override { return counters_.snapshot(); }
  int poll_fd() const noexcept override { return fd_.get(); }
  std::string_view uri() const noexcept override { return uri_; }

 private:
  /// Takes the drop count and returns the receive time on CLOCK_MONOTONIC.
  std::int64_t read_control(msghdr& message) noexcept {
    const std::int64_t monotonic_ns = monotonic_now_ns();
    std::int64_t stamp_ns = monotonic_ns;
    for (cmsghdr* item = CMSG_FIRSTHDR(&message); item != nullptr;
         item = CMSG_NXTHDR(&message, item)) {
      if (item->cmsg_level != SOL_SOCKET) {
        continue;
      }
      if (item->cmsg_type == SO_TIMESTAMPNS) {
        timespec kernel{};
        std::memcpy(&kernel, CMSG_DATA(item), sizeof(kernel));
        const std::int64_t kernel_wall_ns =
            static_cast<std::int64_t>(kernel.tv_sec) * kNsPerSecond + kernel.tv_nsec;
        const std::int64_t age_ns = wall_now_ns() - kernel_wall_ns;
        // A wall-clock step between the stamp and now must not put the frame in the future.
        stamp_ns = age_ns > 0 ? monotonic_ns - age_ns : monotonic_ns;
      } else if (item->cmsg_type == SO_RXQ_OVFL) {
        std::uint32_t dropped = 0;
        std::memcpy(&dropped, CMSG_DATA(item), sizeof(dropped));
        counters_.queue_overflows.raise_to(dropped);
      }
    }
    return stamp_ns;
  }

  detail::UniqueFd fd_;
  std::string uri_;
  detail::BusCounters counters_;
  alignas(cmsghdr) std::array<std::uint8_t, CMSG_SPACE(sizeof(timespec)) +
                                                CMSG_SPACE(sizeof(std::uint32_t))> control_{};
};

Result<void> set_option(int fd, int level, int name, const void* value, socklen_t size,
                        const std::string& where, std::string_view what) {
  if (setsockopt(fd, level, name, value, size) != 0) {
    return fail(where + ": cannot set " + std::string(what) + ": " + errno_text(errno));
  }
  return {};
}

}  // namespace

bool socketcan_available() noexcept {
  const detail::UniqueFd fd(socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW));
  return fd.get() >= 0;
}

Result<std::unique_ptr<CanBus>> open_socketcan(std::string_view ifname,
                                               const SocketCanOptions& options) {
  const std::string uri = "socketcan:" + std::string(ifname);
  const std::string where = "bus '" + uri + "'";
  if (ifname.empty() || ifname.size() >= IFNAMSIZ) {
    return fail(where + ": the interface name must have 1-" + std::to_string(IFNAMSIZ - 1) +
                " characters");
  }
  detail::UniqueFd fd(socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW));
  if (fd.get() < 0) {
    const int error = errno;
    if (error == EAFNOSUPPORT || error == EPROTONOSUPPORT) {
      return fail(where + ": AF_CAN is not available in this kernel (" + errno_text(error) +
                  "); load the can and can_raw modules (modprobe can_raw), or use a CAN-ETH "
                  "bus: caneth:<local_port>@<peer_host>:<peer_port>");
    }
    return fail(where + ": cannot create a raw CAN socket: " + errno_text(error));
  }
  const std::string name(ifname);
  const unsigned index = if_nametoindex(name.c_str());
  if (index == 0) {
    return fail(where + ": no network interface '" + name + "' (" + errno_text(errno) +
                "); a virtual one is made with: ip link add dev " + name +
                " type vcan && ip link set up " + name);
  }
  if (!options.filters.empty()) {
    std::vector<can_filter> filters;
    filters.reserve(options.filters.size());
    for (const CanFilter& filter : options.filters) {
      const canid_t id_mask = filter.extended ? CAN_EFF_MASK : CAN_SFF_MASK;
      filters.push_back(
          can_filter{.can_id = (filter.id & id_mask) | (filter.extended ? CAN_EFF_FLAG : 0U),
                     .can_mask = (filter.mask & id_mask) | CAN_EFF_FLAG});
    }
    auto filtered = set_option(fd.get(), SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(),
                               static_cast<socklen_t>(filters.size() * sizeof(can_filter)), where,
                               "CAN_RAW_FILTER");
    if (!filtered) {
      return std::unexpected(filtered.error());
    }
  }
  const can_err_mask_t error_mask = options.error_mask & CAN_ERR_MASK;
  const int on = 1;
  auto set = set_option(fd.get(), SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &error_mask, sizeof(error_mask),
                        where, "CAN_RAW_ERR_FILTER");
  if (set) {
    set =
        set_option(fd.get(), SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof(on), where, "SO_TIMESTAMPNS");
  }
  if (set) {
    set = set_option(fd.get(), SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof(on), where, "SO_RXQ_OVFL");
  }
  if (!set) {
    return std::unexpected(set.error());
  }
  sockaddr_can address{};
  address.can_family = AF_CAN;
  address.can_ifindex = static_cast<int>(index);
  if (bind(fd.get(), reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0) {
    return fail(where + ": cannot bind to '" + name + "': " + errno_text(errno) +
                " (is it a CAN interface, and up?)");
  }
  return std::make_unique<SocketCanBus>(std::move(fd), uri);
}

}  // namespace mrac::can
