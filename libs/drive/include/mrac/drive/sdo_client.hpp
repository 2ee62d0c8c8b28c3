#pragma once
/// Master side: one expedited SDO transfer at a time to one server node, with a timeout.
/// Driven by received frames and `now_ns`; the caller sends the frames it returns.
#include <cstdint>
#include <optional>

#include "mrac/drive/rx_counters.hpp"
#include "mrac/drive/sdo.hpp"

namespace mrac::drive {

enum class SdoClientStatus : std::uint8_t {
  kIdle,      ///< no transfer yet
  kBusy,      ///< waiting for the response
  kDone,      ///< value() holds the uploaded data (reads)
  kAborted,   ///< the server aborted: abort_code()
  kTimedOut,  ///< no response in time; an abort (kTimeout) was sent
};

class SdoClient {
 public:
  SdoClient(std::uint8_t server_node_id, std::int64_t timeout_ns) noexcept;

  /// Starts an upload. Returns the request to send, or nullopt while a transfer is busy.
  std::optional<CanFrame> read(std::uint16_t index, std::uint8_t sub_index,
                               std::int64_t now_ns) noexcept;
  /// Starts a download of `size_bytes` (1-4) bytes of `value`.
  std::optional<CanFrame> write(std::uint16_t index, std::uint8_t sub_index, std::uint32_t value,
                                std::uint8_t size_bytes, std::int64_t now_ns) noexcept;

  /// Consumes the server's response (0x580 + node) to the pending transfer.
  RxResult handle(const CanFrame& frame) noexcept;
  /// Times the transfer out; returns the abort frame to send when it does.
  std::optional<CanFrame> tick(std::int64_t now_ns) noexcept;

  SdoClientStatus status() const noexcept { return status_; }
  bool busy() const noexcept { return status_ == SdoClientStatus::kBusy; }
  std::uint32_t value() const noexcept { return value_; }
  std::uint8_t size_bytes() const noexcept { return size_bytes_; }
  SdoAbortCode abort_code() const noexcept { return abort_code_; }
  const RxCounters& rx_counters() const noexcept { return rx_; }

 private:
  std::optional<CanFrame> start(const SdoRequest& request, std::int64_t now_ns) noexcept;

  std::uint8_t node_id_;
  std::int64_t timeout_ns_;
  SdoClientStatus status_ = SdoClientStatus::kIdle;
  SdoRequestType pending_ = SdoRequestType::kUpload;
  std::uint16_t index_ = 0;
  std::uint8_t sub_index_ = 0;
  std::int64_t deadline_ns_ = 0;
  std::uint32_t value_ = 0;
  std::uint8_t size_bytes_ = 0;
  SdoAbortCode abort_code_ = SdoAbortCode::kNone;
  RxCounters rx_;
};

}  // namespace mrac::drive
