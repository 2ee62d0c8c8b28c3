#pragma once
/// CAN-ETH backend: CAN frames in UDP datagrams (see caneth_codec.hpp for the format).
/// The socket is non-blocking and unconnected: frames go to the peer with sendto(2). Only
/// datagrams whose source address and port are the peer's are decoded, strictly (a malformed
/// one is counted and dropped); any other sender's are counted as foreign and dropped unread (a
/// connect(2)ed socket would drop them uncounted, and report the peer's ICMP errors on receive).
/// One received datagram is queued in a fixed ring and handed out one frame per call.
#include <memory>

#include "mrac/can/bus_uri.hpp"
#include "mrac/can/can_bus.hpp"

namespace mrac::can {

/// Binds `uri.local_port` (on 127.0.0.1 when the peer is loopback, else on every address).
/// `uri_text` is what `CanBus::uri()` reports and what errors quote.
Result<std::unique_ptr<CanBus>> open_caneth(const CanEthUri& uri, std::string_view uri_text);

}  // namespace mrac::can
