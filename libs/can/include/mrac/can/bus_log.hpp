#pragma once
/// Bus logs in the candump `-L` format, which can-utils (canplayer, log2asc) read:
///   (1700000000.123456) can0 123#DEADBEEF
/// Standard ids are 3 hex digits, extended ids 8, RTR frames `123#R` (or `123#R3` with a
/// non-zero DLC), error frames carry the CAN_ERR_FLAG 0x20000000 in an 8-digit id. Classic CAN.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "mrac/can/can_bus.hpp"

namespace mrac::can {

/// Longest line `format_log_line` writes, newline included (a 15-character interface name).
inline constexpr std::size_t kMaxLogLineBytes = 64;

/// Writes one log line, newline included, into `out`; returns its length, or 0 if `out` is too
/// short, the frame is invalid, `wall_time_ns` is negative or `iface` is empty or longer than
/// 15 characters. Real-time: no allocation, locks or I/O.
std::size_t format_log_line(const CanFrame& frame, std::int64_t wall_time_ns,
                            std::string_view iface, std::span<char> out) noexcept;

/// One parsed log line.
struct LogRecord {
  std::int64_t wall_time_ns = 0;  ///< microsecond resolution, as in the file
  std::string iface;
  CanFrame frame;
};

/// Parses one log line (a trailing newline is allowed). Not for hot paths.
Result<LogRecord> parse_log_line(std::string_view line);

/// Clocks a log writer reads; tests replace them with simulated ones.
struct LogClock {
  std::int64_t (*wall_ns)() noexcept = &wall_now_ns;            ///< time stamps in the file
  std::int64_t (*monotonic_ns)() noexcept = &monotonic_now_ns;  ///< the flush interval
};

/// A buffered candump `-L` writer. The buffer is flushed when full, when a line is logged
/// more than a second after the last flush, on `flush_if_due()` / `flush()`, and on close.
class BusLogWriter {
 public:
  static constexpr std::int64_t kFlushInterval_ns = 1'000'000'000;
  static constexpr std::size_t kBufferBytes = std::size_t{64} * 1024;

  /// Creates (truncates) `path`. `iface` is the interface name written on every line.
  static Result<BusLogWriter> open(const std::string& path, std::string_view iface,
                                   LogClock clock = {});

  BusLogWriter(BusLogWriter&& other) noexcept;
  BusLogWriter& operator=(BusLogWriter&& other) noexcept;
  BusLogWriter(const BusLogWriter&) = delete;
  BusLogWriter& operator=(const BusLogWriter&) = delete;
  ~BusLogWriter();

  /// Appends one line stamped `wall_time_ns` (CLOCK_REALTIME).
  /// Real-time: no allocation or locks; one write(2) when a flush is due.
  void log(const CanFrame& frame, std::int64_t wall_time_ns) noexcept;

  /// Appends one line stamped with the writer's wall clock now.
  void log(const CanFrame& frame) noexcept { log(frame, clock_.wall_ns()); }

  /// Flushes when the last flush is more than a second ago. Call it from an idle loop too.
  void flush_if_due() noexcept;

  /// Writes the buffer out; false on a write error (counted; the buffered lines are dropped).
  bool flush() noexcept;

  /// Flushes and closes the file; later calls to log() do nothing.
  void close() noexcept;

  std::uint64_t lines_logged() const noexcept { return lines_logged_; }
  std::uint64_t lines_lost() const noexcept { return lines_lost_; }
  std::uint64_t write_errors() const noexcept { return write_errors_; }
  const LogClock& clock() const noexcept { return clock_; }

 private:
  BusLogWriter(int fd, std::string_view iface, LogClock clock);

  int fd_ = -1;
  char iface_[16] = {};
  std::size_t iface_length_ = 0;
  LogClock clock_;
  std::unique_ptr<char[]> buffer_;
  std::size_t used_ = 0;
  std::size_t lines_buffered_ = 0;
  std::int64_t last_flush_ns_ = 0;
  std::uint64_t lines_logged_ = 0;
  std::uint64_t lines_lost_ = 0;
  std::uint64_t write_errors_ = 0;
};

/// Which frames a BusLoggingBus writes to its log.
enum class LogDirection : std::uint8_t { kReceived, kSent, kBoth };

/// A bus decorator that logs frames as they pass, like candump on the same interface (which
/// sees both directions). Frames of a failed send are not logged. Received frames are stamped
/// with their receive time; sent frames with the time of the send.
class BusLoggingBus final : public CanBus {
 public:
  BusLoggingBus(std::unique_ptr<CanBus> inner, BusLogWriter writer,
                LogDirection direction = LogDirection::kBoth) noexcept;

  BusStatus send(const CanFrame& frame) noexcept override;
  BusStatus send_batch(std::span<const CanFrame> frames) noexcept override;
  BusStatus receive(ReceivedFrame& out, std::chrono::nanoseconds timeout) noexcept override;
  BusStats stats() const noexcept override { return inner_->stats(); }
  int poll_fd() const noexcept override { return inner_->poll_fd(); }
  std::string_view uri() const noexcept override { return inner_->uri(); }

  const BusLogWriter& writer() const noexcept { return writer_; }
  BusLogWriter& writer() noexcept { return writer_; }

 private:
  std::unique_ptr<CanBus> inner_;
  BusLogWriter writer_;
  LogDirection direction_;
};

}  // namespace mrac::can
