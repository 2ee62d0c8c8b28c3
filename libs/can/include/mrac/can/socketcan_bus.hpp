#pragma once
/// SocketCAN backend: a raw AF_CAN socket (CAN_RAW) bound to one interface, non-blocking,
/// with receive filters, an error-frame mask, SO_TIMESTAMPNS receive stamps and SO_RXQ_OVFL
/// drop counts. Error frames are delivered with `CanFrame::error = true`, `id` holding the
/// CAN_ERR_* class bits and `data` the details (linux/can/error.h).
#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "mrac/can/can_bus.hpp"

namespace mrac::can {

/// Accepts a frame when (frame id & mask) == (id & mask) and the id format matches.
struct CanFilter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;
  bool extended = false;
};

/// Every CAN_ERR_* class: controller problems, protocol violations, bus-off, restarts, ...
inline constexpr std::uint32_t kAllErrorClasses = 0x1FFFFFFF;

struct SocketCanOptions {
  std::vector<CanFilter> filters;               ///< empty: accept every frame
  std::uint32_t error_mask = kAllErrorClasses;  ///< CAN_RAW_ERR_FILTER; 0: no error frames
};

/// True when this kernel can create AF_CAN raw sockets.
bool socketcan_available() noexcept;

/// Opens `ifname`. Errors say when the kernel has no AF_CAN, or the interface does not exist.
Result<std::unique_ptr<CanBus>> open_socketcan(std::string_view ifname,
                                               const SocketCanOptions& options = {});

}  // namespace mrac::can
