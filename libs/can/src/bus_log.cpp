#include "mrac/can/bus_log.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <string>
#include <system_error>
#include <utility>

namespace mrac::can {
namespace {

constexpr std::int64_t kNsPerSecond = 1'000'000'000;
constexpr std::int64_t kNsPerMicrosecond = 1'000;
constexpr std::uint32_t kErrorFlag = 0x20000000;  // CAN_ERR_FLAG in candump's ids
constexpr std::size_t kMaxIfnameLength = 15;
constexpr char kHexDigits[] = "0123456789ABCDEF";

bool valid_iface(std::string_view iface) noexcept {
  return !iface.empty() && iface.size() <= kMaxIfnameLength &&
         iface.find_first_of(" \t\r\n#()") == std::string_view::npos;
}

/// Appends characters to a fixed buffer; `ok()` turns false when it would overflow.
class LineBuilder {
 public:
  explicit LineBuilder(std::span<char> out) noexcept : out_(out) {}

  void put(char c) noexcept {
    if (used_ < out_.size()) {
      out_[used_] = c;
    } else {
      overflow_ = true;
    }
    ++used_;
  }
  void put(std::string_view text) noexcept {
    for (const char c : text) {
      put(c);
    }
  }
  void put_decimal(std::uint64_t value, int min_digits) noexcept {
    char digits[20];
    int count = 0;
    do {
      digits[count++] = static_cast<char>('0' + value % 10);
      value /= 10;
    } while (value != 0 || count < min_digits);
    while (count > 0) {
      put(digits[--count]);
    }
  }
  void put_hex(std::uint32_t value, int digits) noexcept {
    for (int shift = 4 * (digits - 1); shift >= 0; shift -= 4) {
      put(kHexDigits[(value >> shift) & 0xF]);
    }
  }
  bool ok() const noexcept { return !overflow_; }
  std::size_t size() const noexcept { return used_; }

 private:
  std::span<char> out_;
  std::size_t used_ = 0;
  bool overflow_ = false;
};

std::unexpected<Error> line_error(std::string_view line, std::string_view problem) {
  return fail("bus log line '" + std::string(line) + "': " + std::string(problem));
}

int hex_value(char c) noexcept {
  if (c >= '0' && c <= '9') {
    return c - '0';
  }
  if (c >= 'A' && c <= 'F') {
    return c - 'A' + 10;
  }
  if (c >= 'a' && c <= 'f') {
    return c - 'a' + 10;
  }
  return -1;
}

bool parse_hex(std::string_view text, std::uint32_t& value) noexcept {
  value = 0;
  for (const char c : text) {
    const int digit = hex_value(c);
    if (digit < 0) {
      return false;
    }
    value = (value << 4) | static_cast<std::uint32_t>(digit);
  }
  return !text.empty();
}

bool parse_decimal(std::string_view text, std::int64_t& value) noexcept {
  value = 0;
  for (const char c : text) {
    if (c < '0' || c > '9') {
      return false;
    }
    value = value * 10 + (c - '0');
  }
  return !text.empty();
}

/// `(seconds.fraction)` to nanoseconds; at most 9 fraction digits and 10 second digits.
bool parse_stamp(std::string_view text, std::int64_t& wall_time_ns) noexcept {
  const std::size_t dot = text.find('.');
  if (dot == std::string_view::npos) {
    return false;
  }
  const std::string_view seconds_text = text.substr(0, dot);
  std::string_view fraction_text = text.substr(dot + 1);
  std::int64_t seconds = 0;
  std::int64_t fraction = 0;
  if (seconds_text.size() > 10 || fraction_text.size() > 9 ||
      !parse_decimal(seconds_text, seconds) || !parse_decimal(fraction_text, fraction)) {
    return false;
  }
  for (std::size_t digits = fraction_text.size(); digits < 9; ++digits) {
    fraction *= 10;
  }
  wall_time_ns = seconds * kNsPerSecond + fraction;
  return true;
}

Result<CanFrame> parse_frame(std::string_view line, std::string_view text) {
  const std::size_t hash = text.find('#');
  if (hash == std::string_view::npos) {
    return line_error(line, "no '#' between the id and the data");
  }
  const std::string_view id_text = text.substr(0, hash);
  std::string_view data_text = text.substr(hash + 1);
  CanFrame frame;
  std::uint32_t id = 0;
  if ((id_text.size() != 3 && id_text.size() != 8) || !parse_hex(id_text, id)) {
    return line_error(line, "the id must be 3 (standard) or 8 (extended) hex digits");
  }
  if (id_text.size() == 3) {
    if (id > kMaxStandardId) {
      return line_error(line, "standard id above 7FF");
    }
  } else if ((id & ~(kErrorFlag | kMaxExtendedId)) != 0) {
    return line_error(line, "extended id above 1FFFFFFF");
  } else {
    frame.error = (id & kErrorFlag) != 0;
    frame.extended = !frame.error;
    id &= kMaxExtendedId;
  }
  frame.id = id;
  if (data_text.starts_with('#')) {
    return line_error(line, "CAN FD frames are not supported (classic CAN only)");
  }
  if (data_text.starts_with('R') || data_text.starts_with('r')) {
    frame.rtr = true;
    data_text.remove_prefix(1);
    const int dlc = data_text.size() == 1 ? hex_value(data_text[0]) : 0;
    if (data_text.size() > 1 || dlc < 0 || dlc > kMaxDlc) {
      return line_error(line, "an RTR frame is 'R' with at most one DLC digit 0-8");
    }
    frame.dlc = static_cast<std::uint8_t>(dlc);
    return frame;
  }
  if (data_text.size() % 2 != 0 || data_text.size() > std::size_t{2} * kMaxDlc) {
    return line_error(line, "the data must be 0-8 bytes of two hex digits each");
  }
  frame.dlc = static_cast<std::uint8_t>(data_text.size() / 2);
  for (std::size_t i = 0; i < frame.dlc; ++i) {
    std::uint32_t byte = 0;
    if (!parse_hex(data_text.substr(2 * i, 2), byte)) {
      return line_error(line, "the data must be 0-8 bytes of two hex digits each");
    }
    frame.data[i] = static_cast<std::uint8_t>(byte);
  }
  return frame;
}

}  // namespace

std::size_t format_log_line(const CanFrame& frame, std::int64_t wall_time_ns,
                            std::string_view iface, std::span<char> out) noexcept {
  const std::uint32_t max_id = (frame.extended || frame.error) ? kMaxExtendedId : kMaxStandardId;
  if (frame.dlc > kMaxDlc || frame.id > max_id || wall_time_ns < 0 || !valid_iface(iface)) {
    return 0;
  }
  LineBuilder line(out);
  line.put('(');
  line.put_decimal(static_cast<std::uint64_t>(wall_time_ns / kNsPerSecond), 1);
  line.put('.');
  line.put_decimal(static_cast<std::uint64_t>((wall_time_ns % kNsPerSecond) / kNsPerMicrosecond),
                   6);
  line.put(") ");
  line.put(iface);
  line.put(' ');
  if (frame.error) {
    line.put_hex(frame.id | kErrorFlag, 8);
  } else if (frame.extended) {
    line.put_hex(frame.id, 8);
  } else {
    line.put_hex(frame.id, 3);
  }
  line.put('#');
  if (frame.rtr && !frame.error) {
    line.put('R');
    if (frame.dlc > 0) {
      line.put(kHexDigits[frame.dlc]);
    }
  } else {
    for (std::size_t i = 0; i < frame.dlc; ++i) {
      line.put_hex(frame.data[i], 2);
    }
  }
  line.put('\n');
  return line.ok() ? line.size() : 0;
}

Result<LogRecord> parse_log_line(std::string_view line) {
  std::string_view text = line;
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r' || text.back() == ' ')) {
    text.remove_suffix(1);
  }
  if (!text.starts_with('(')) {
    return line_error(line, "does not start with '(seconds.microseconds)'");
  }
  const std::size_t close = text.find(") ");
  LogRecord record;
  if (close == std::string_view::npos ||
      !parse_stamp(text.substr(1, close - 1), record.wall_time_ns)) {
    return line_error(line, "the time stamp is not '(seconds.microseconds)'");
  }
  text.remove_prefix(close + 2);
  const std::size_t space = text.find(' ');
  if (space == std::string_view::npos || !valid_iface(text.substr(0, space))) {
    return line_error(line, "no interface name of 1-15 characters after the time stamp");
  }
  record.iface = std::string(text.substr(0, space));
  text.remove_prefix(space + 1);
  if (text.find(' ') != std::string_view::npos) {
    return line_error(line, "unexpected text after the frame");
  }
  auto frame = parse_frame(line, text);
  if (!frame) {
    return std::unexpected(frame.error());
  }
  record.frame = *frame;
  return record;
}

BusLogWriter::BusLogWriter(int fd, std::string_view iface, LogClock clock)
    : fd_(fd),
      iface_length_(iface.size()),
      clock_(clock),
      buffer_(std::make_unique<char[]>(kBufferBytes)),
      last_flush_ns_(clock.monotonic_ns()) {
  std::copy(iface.begin(), iface.end(), iface_);
}

Result<BusLogWriter> BusLogWriter::open(const std::string& path, std::string_view iface,
                                        LogClock clock) {
  if (!valid_iface(iface)) {
    return fail("bus log '" + path + "': interface name '" + std::string(iface) +
                "' must have 1-15 characters and no spaces");
  }
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    return fail("bus log '" + path +
                "': cannot create it: " + std::system_category().message(errno));
  }
  return BusLogWriter(fd, iface, clock);
}

BusLogWriter::BusLogWriter(BusLogWriter&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)),
      iface_length_(other.iface_length_),
      clock_(other.clock_),
      buffer_(std::move(other.buffer_)),
      used_(std::exchange(other.used_, 0)),
      lines_buffered_(std::exchange(other.lines_buffered_, 0)),
      last_flush_ns_(other.last_flush_ns_),
      lines_logged_(other.lines_logged_),
      lines_lost_(other.lines_lost_),
      write_errors_(other.write_errors_) {
  std::copy(std::begin(other.iface_), std::end(other.iface_), iface_);
}

BusLogWriter& BusLogWriter::operator=(BusLogWriter&& other) noexcept {
  if (this != &other) {
    close();
    fd_ = std::exchange(other.fd_, -1);
    std::copy(std::begin(other.iface_), std::end(other.iface_), iface_);
    iface_length_ = other.iface_length_;
    clock_ = other.clock_;
    buffer_ = std::move(other.buffer_);
    used_ = std::exchange(other.used_, 0);
    lines_buffered_ = std::exchange(other.lines_buffered_, 0);
    last_flush_ns_ = other.last_flush_ns_;
    lines_logged_ = other.lines_logged_;
    lines_lost_ = other.lines_lost_;
    write_errors_ = other.write_errors_;
  }
  return *this;
}

BusLogWriter::~BusLogWriter() { close(); }

void BusLogWriter::log(const CanFrame& frame, std::int64_t wall_time_ns) noexcept {
  if (fd_ < 0) {
    return;
  }
  if (kBufferBytes - used_ < kMaxLogLineBytes) {
    flush();
  }
  const std::size_t length =
      format_log_line(frame, wall_time_ns, std::string_view(iface_, iface_length_),
                      std::span<char>(buffer_.get() + used_, kBufferBytes - used_));
  if (length == 0) {
    ++lines_lost_;
    return;
  }
  used_ += length;
  ++lines_buffered_;
  ++lines_logged_;
  flush_if_due();
}

void BusLogWriter::flush_if_due() noexcept {
  if (used_ > 0 && clock_.monotonic_ns() - last_flush_ns_ >= kFlushInterval_ns) {
    flush();
  }
}

bool BusLogWriter::flush() noexcept {
  if (fd_ < 0) {
    return false;
  }
  last_flush_ns_ = clock_.monotonic_ns();
  std::size_t written = 0;
  bool ok = true;
  while (written < used_) {
    const ssize_t result = ::write(fd_, buffer_.get() + written, used_ - written);
    if (result < 0 && errno == EINTR) {
      continue;
    }
    if (result <= 0) {
      ++write_errors_;
      lines_lost_ += lines_buffered_;
      ok = false;
      break;
    }
    written += static_cast<std::size_t>(result);
  }
  used_ = 0;
  lines_buffered_ = 0;
  return ok;
}

void BusLogWriter::close() noexcept {
  if (fd_ < 0) {
    return;
  }
  flush();
  ::close(fd_);
  fd_ = -1;
}

BusLoggingBus::BusLoggingBus(std::unique_ptr<CanBus> inner, BusLogWriter writer,
                             LogDirection direction) noexcept
    : inner_(std::move(inner)), writer_(std::move(writer)), direction_(direction) {}

BusStatus BusLoggingBus::send(const CanFrame& frame) noexcept {
  const BusStatus status = inner_->send(frame);
  if (status == BusStatus::kOk && direction_ != LogDirection::kReceived) {
    writer_.log(frame);
  } else {
    writer_.flush_if_due();
  }
  return status;
}

BusStatus BusLoggingBus::send_batch(std::span<const CanFrame> frames) noexcept {
  const BusStatus status = inner_->send_batch(frames);
  if (status == BusStatus::kOk && direction_ != LogDirection::kReceived) {
    const std::int64_t wall_ns = writer_.clock().wall_ns();
    for (const CanFrame& frame : frames) {
      writer_.log(frame, wall_ns);
    }
  } else {
    writer_.flush_if_due();
  }
  return status;
}

BusStatus BusLoggingBus::receive(ReceivedFrame& out, std::chrono::nanoseconds timeout) noexcept {
  const BusStatus status = inner_->receive(out, timeout);
  if (status == BusStatus::kOk && direction_ != LogDirection::kSent) {
    const LogClock& clock = writer_.clock();
    const std::int64_t age_ns = std::max<std::int64_t>(0, clock.monotonic_ns() - out.stamp_ns);
    writer_.log(out.frame, clock.wall_ns() - age_ns);
  } else {
    writer_.flush_if_due();
  }
  return status;
}

}  // namespace mrac::can
