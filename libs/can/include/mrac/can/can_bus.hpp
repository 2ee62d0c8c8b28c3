#pragma once
/// The one virtual seam between the CAN wire and the rest of the system: a bus that sends and
/// receives classic CAN frames. Backends: SocketCAN (`socketcan:<ifname>`) and CAN-ETH over UDP
/// (`caneth:<local_port>@<peer_host>:<peer_port>`).
#include <chrono>
#include <cstdint>
#include <memory>
#include <span>
#include <string_view>

#include "mrac/can/can_frame.hpp"
#include "mrac/common/error.hpp"

namespace mrac::can {

/// A frame as it came off the bus.
struct ReceivedFrame {
  CanFrame frame;
  /// Receive time, CLOCK_MONOTONIC nanoseconds on every backend (comparable with
  /// `monotonic_now_ns()` and with loops that run on CLOCK_MONOTONIC). CAN-ETH: read from the
  /// clock when the datagram is taken from the socket (all frames of a datagram share it).
  /// SocketCAN: the kernel's SO_TIMESTAMPNS stamp, moved from CLOCK_REALTIME to CLOCK_MONOTONIC.
  std::int64_t stamp_ns = 0;
};

/// Outcome of a hot-path bus call.
enum class BusStatus : std::uint8_t {
  kOk,       ///< sent, or one frame received
  kTimeout,  ///< nothing valid arrived before the timeout
  kError,    ///< a socket error or an invalid frame; counted in BusStats
};

std::string_view to_string(BusStatus status) noexcept;

/// Counters since the bus was opened. A datagram is one CAN-ETH UDP datagram (always 0 on
/// SocketCAN).
struct BusStats {
  std::uint64_t frames_sent = 0;
  std::uint64_t frames_received = 0;  ///< valid frames taken off the bus, error frames included
  std::uint64_t error_frames = 0;     ///< SocketCAN error frames received (`error = true`)
  std::uint64_t datagrams_sent = 0;
  std::uint64_t datagrams_received = 0;  ///< every datagram read, foreign and malformed included
  /// Dropped undecoded: the source address or port is not the URI's peer (another master, a
  /// probe). SocketCAN cannot tell senders apart (a physical bus has no sender address): 0.
  std::uint64_t foreign_datagrams = 0;
  std::uint64_t malformed_datagrams = 0;  ///< from the peer, rejected as a whole by the decoder
  std::uint64_t invalid_frames = 0;       ///< refused on send (bad id/DLC, error frame on CAN-ETH)
                                          ///< or a received frame that is not classic CAN
  std::uint64_t send_errors = 0;          ///< the kernel refused a frame or datagram
  std::uint64_t receive_errors = 0;       ///< a receive call failed (not a timeout)
  std::uint64_t queue_overflows = 0;      ///< frames/datagrams the kernel dropped (SO_RXQ_OVFL)
};

/// A CAN bus. Opened by `open_bus()`; nothing allocates after that.
/// Threading: one thread may send while another receives; `stats()` may be called from any.
class CanBus {
 public:
  virtual ~CanBus() = default;
  CanBus() = default;
  CanBus(const CanBus&) = delete;
  CanBus& operator=(const CanBus&) = delete;
  CanBus(CanBus&&) = delete;
  CanBus& operator=(CanBus&&) = delete;

  /// Sends one frame. kError when the frame is invalid or the kernel refuses it.
  /// Real-time: no allocation, locks or blocking.
  virtual BusStatus send(const CanFrame& frame) noexcept = 0;

  /// Sends the frames of one cycle in order. CAN-ETH packs them into as few datagrams as
  /// possible (16 frames each). Invalid frames are skipped and counted and the rest is sent;
  /// the result is kOk only when every frame went out.
  /// Real-time: no allocation, locks or blocking.
  virtual BusStatus send_batch(std::span<const CanFrame> frames) noexcept = 0;

  /// Waits at most `timeout` for one frame (0: poll without waiting). Malformed input and
  /// CAN-ETH datagrams from a sender other than the peer are counted and skipped; they never
  /// reach `out`. On kTimeout and kError, `out` is unchanged.
  /// Real-time: no allocation or locks; blocks in ppoll(2) for at most `timeout`.
  virtual BusStatus receive(ReceivedFrame& out, std::chrono::nanoseconds timeout) noexcept = 0;

  virtual BusStats stats() const noexcept = 0;

  /// A file descriptor that becomes readable when a frame may be waiting (for an event loop).
  /// Frames already buffered inside the bus do not make it readable: drain with timeout 0.
  virtual int poll_fd() const noexcept = 0;

  /// The URI the bus was opened with.
  virtual std::string_view uri() const noexcept = 0;
};

/// Opens `socketcan:<ifname>` or `caneth:<local_port>@<peer_host>:<peer_port>` (see
/// bus_uri.hpp). The error names the URI and what is wrong with it.
Result<std::unique_ptr<CanBus>> open_bus(std::string_view uri);

/// CLOCK_MONOTONIC in nanoseconds, the clock of `ReceivedFrame::stamp_ns`.
std::int64_t monotonic_now_ns() noexcept;

/// CLOCK_REALTIME in nanoseconds since the Unix epoch (bus log time stamps).
std::int64_t wall_now_ns() noexcept;

}  // namespace mrac::can
