#include "mrac/can/caneth_bus.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <string>
#include <system_error>
#include <utility>

#include "bus_counters.hpp"
#include "mrac/can/caneth_codec.hpp"
#include "mrac/can/fixed_ring.hpp"
#include "socket_wait.hpp"

namespace mrac::can {
namespace {

/// After this many datagrams in one receive() call, a flood of malformed or foreign datagrams
/// cannot keep the caller past its deadline.
constexpr int kMinReadsPerCall = 64;

std::string errno_text(int error) { return std::system_category().message(error); }

std::string ipv4_text(std::uint32_t ipv4) {
  return std::to_string(ipv4 >> 24) + "." + std::to_string((ipv4 >> 16) & 0xFF) + "." +
         std::to_string((ipv4 >> 8) & 0xFF) + "." + std::to_string(ipv4 & 0xFF);
}

class CanEthBus final : public CanBus {
 public:
  CanEthBus(detail::UniqueFd fd, const sockaddr_in& peer, std::string_view uri)
      : fd_(std::move(fd)), peer_(peer), uri_(uri) {}

  BusStatus send(const CanFrame& frame) noexcept override {
    return send_batch(std::span<const CanFrame>(&frame, 1));
  }

  BusStatus send_batch(std::span<const CanFrame> frames) noexcept override {
    bool all_sent = true;
    std::size_t chunk_size = 0;
    for (const CanFrame& frame : frames) {
      if (!is_valid(frame) || frame.error) {
        counters_.invalid_frames.add();
        all_sent = false;
        continue;
      }
      tx_chunk_[chunk_size++] = frame;
      if (chunk_size == kCanEthMaxFrames) {
        all_sent = send_datagram(chunk_size) && all_sent;
        chunk_size = 0;
      }
    }
    if (chunk_size > 0) {
      all_sent = send_datagram(chunk_size) && all_sent;
    }
    return all_sent ? BusStatus::kOk : BusStatus::kError;
  }

  BusStatus receive(ReceivedFrame& out, std::chrono::nanoseconds timeout) noexcept override {
    if (pending_.pop(out)) {
      return BusStatus::kOk;
    }
    const std::int64_t deadline_ns = detail::deadline_after(timeout);
    int reads = 0;
    while (true) {
      switch (read_datagram()) {
        case ReadResult::kFrames:
          pending_.pop(out);
          return BusStatus::kOk;
        case ReadResult::kMalformed:
        case ReadResult::kForeign:
          if (++reads >= kMinReadsPerCall && monotonic_now_ns() >= deadline_ns) {
            return BusStatus::kTimeout;
          }
          break;
        case ReadResult::kEmpty:
          switch (detail::wait_readable(fd_.get(), deadline_ns)) {
            case detail::WaitResult::kReadable:
              break;
            case detail::WaitResult::kTimeout:
              return BusStatus::kTimeout;
            case detail::WaitResult::kError:
              counters_.receive_errors.add();
              return BusStatus::kError;
          }
          break;
        case ReadResult::kError:
          return BusStatus::kError;
      }
    }
  }

  BusStats stats() const noexcept override { return counters_.snapshot(); }
  int poll_fd() const noexcept override { return fd_.get(); }
  std::string_view uri() const noexcept override { return uri_; }

 private:
  enum class ReadResult : std::uint8_t { kFrames, kMalformed, kForeign, kEmpty, kError };

  bool send_datagram(std::size_t frame_count) noexcept {
    const std::size_t bytes =
        encode_datagram(std::span<const CanFrame>(tx_chunk_.data(), frame_count), tx_bytes_);
    ssize_t sent = -1;
    do {
      sent = sendto(fd_.get(), tx_bytes_.data(), bytes, MSG_DONTWAIT | MSG_NOSIGNAL,
                    reinterpret_cast<const sockaddr*>(&peer_), sizeof(peer_));
    } while (sent < 0 && errno == EINTR);
    if (sent != static_cast<ssize_t>(bytes)) {
      counters_.send_errors.add();
      return false;
    }
    counters_.datagrams_sent.add();
    counters_.frames_sent.add(frame_count);
    return true;
  }

  /// Reads one datagram without waiting; a valid one from the peer fills `pending_`.
  ReadResult read_datagram() noexcept {
    iovec buffer{.iov_base = rx_bytes_.data(), .iov_len = rx_bytes_.size()};
    sockaddr_in source{};
    msghdr message{};
    message.msg_name = &source;
    message.msg_namelen = sizeof(source);
    message.msg_iov = &buffer;
    message.msg_iovlen = 1;
    message.msg_control = control_.data();
    message.msg_controllen = control_.size();
    ssize_t received = -1;
    do {
      received = recvmsg(fd_.get(), &message, MSG_DONTWAIT);
    } while (received < 0 && errno == EINTR);
    if (received < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK) {
        return ReadResult::kEmpty;
      }
      counters_.receive_errors.add();
      return ReadResult::kError;
    }
    const std::int64_t stamp_ns = monotonic_now_ns();
    counters_.datagrams_received.add();
    read_drop_count(message);
    if (!from_peer(message, source)) {
      counters_.foreign_datagrams.add();
      return ReadResult::kForeign;
    }
    const DecodeResult decoded = decode_datagram(
        std::span<const std::uint8_t>(rx_bytes_.data(), static_cast<std::size_t>(received)),
        decoded_);
    if (decoded.status != DatagramStatus::kOk) {
      counters_.malformed_datagrams.add();
      return ReadResult::kMalformed;
    }
    for (std::size_t i = 0; i < decoded.count; ++i) {
      pending_.push(ReceivedFrame{.frame = decoded_[i], .stamp_ns = stamp_ns});
    }
    counters_.frames_received.add(decoded.count);
    return ReadResult::kFrames;
  }

  bool from_peer(const msghdr& message, const sockaddr_in& source) const noexcept {
    return message.msg_namelen == sizeof(source) && source.sin_family == AF_INET &&
           source.sin_addr.s_addr == peer_.sin_addr.s_addr && source.sin_port == peer_.sin_port;
  }

  void read_drop_count(msghdr& message) noexcept {
    for (cmsghdr* item = CMSG_FIRSTHDR(&message); item != nullptr;
         item = CMSG_NXTHDR(&message, item)) {
      if (item->cmsg_level == SOL_SOCKET && item->cmsg_type == SO_RXQ_OVFL) {
        std::uint32_t dropped = 0;
        std::memcpy(&dropped, CMSG_DATA(item), sizeof(dropped));
        counters_.queue_overflows.raise_to(dropped);
      }
    }
  }

  detail::UniqueFd fd_;
  sockaddr_in peer_;
  std::string uri_;
  detail::BusCounters counters_;
  // Send path only.
  std::array<CanFrame, kCanEthMaxFrames> tx_chunk_{};
  std::array<std::uint8_t, kCanEthMaxDatagramBytes> tx_bytes_{};
  // Receive path only. One byte more than the largest datagram, so a longer one is seen.
  std::array<std::uint8_t, kCanEthMaxDatagramBytes + 1> rx_bytes_{};
  std::array<CanFrame, kCanEthMaxFrames> decoded_{};
  FixedRing<ReceivedFrame, kCanEthMaxFrames> pending_;
  alignas(cmsghdr) std::array<std::uint8_t, CMSG_SPACE(sizeof(std::uint32_t))> control_{};
};

}  // namespace

Result<std::unique_ptr<CanBus>> open_caneth(const CanEthUri& uri, std::string_view uri_text) {
  const std::string where = "bus '" + std::string(uri_text) + "'";
  detail::UniqueFd fd(socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0));
  if (fd.get() < 0) {
    return fail(where + ": cannot create a UDP socket: " + errno_text(errno));
  }
  const int on = 1;
  if (setsockopt(fd.get(), SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof(on)) != 0) {
    return fail(where + ": cannot enable SO_RXQ_OVFL: " + errno_text(errno));
  }
  const std::uint32_t local_ipv4 = uri.peer_is_loopback() ? INADDR_LOOPBACK : INADDR_ANY;
  sockaddr_in local{};
  local.sin_family = AF_INET;
  local.sin_port = htons(uri.local_port);
  local.sin_addr.s_addr = htonl(local_ipv4);
  if (bind(fd.get(), reinterpret_cast<const sockaddr*>(&local), sizeof(local)) != 0) {
    const int error = errno;
    std::string message = where + ": cannot bind UDP port " + std::to_string(uri.local_port) +
                          " on " + ipv4_text(local_ipv4) + ": " + errno_text(error);
    if (error == EADDRINUSE) {
      message += " (is another process already using this bus?)";
    }
    return fail(message);
  }
  sockaddr_in peer{};
  peer.sin_family = AF_INET;
  peer.sin_port = htons(uri.peer_port);
  peer.sin_addr.s_addr = htonl(uri.peer_ipv4);
  return std::make_unique<CanEthBus>(std::move(fd), peer, uri_text);
}

}  // namespace mrac::can
