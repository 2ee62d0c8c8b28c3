#pragma once
// Two CAN-ETH buses talking to each other on 127.0.0.1. Ports come from 42000-47999, in
// even/odd pairs, starting at a point derived from the process id, so that test processes that
// run at the same time (ctest -j, other build trees) do not meet; a port in use is skipped.
// Both buses are null when no free pair was found.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <memory>
#include <string>

#include "mrac/can/can_bus.hpp"

namespace mrac::can::testing {

struct LoopbackPair {
  std::unique_ptr<CanBus> a;
  std::unique_ptr<CanBus> b;
  std::uint16_t port_a = 0;
  std::uint16_t port_b = 0;
};

inline std::string caneth_uri(std::uint16_t local_port, std::uint16_t peer_port) {
  return "caneth:" + std::to_string(local_port) + "@127.0.0.1:" + std::to_string(peer_port);
}

inline LoopbackPair open_loopback_pair() {
  constexpr unsigned kFirstPort = 42000;
  constexpr unsigned kPairs = 3000;
  const auto start = static_cast<unsigned>(getpid()) * 7919U;
  for (unsigned attempt = 0; attempt < 64; ++attempt) {
    const auto port_a = static_cast<std::uint16_t>(kFirstPort + 2 * ((start + attempt) % kPairs));
    const auto port_b = static_cast<std::uint16_t>(port_a + 1);
    auto a = open_bus(caneth_uri(port_a, port_b));
    if (!a) {
      continue;
    }
    auto b = open_bus(caneth_uri(port_b, port_a));
    if (!b) {
      continue;
    }
    return LoopbackPair{std::move(*a), std::move(*b), port_a, port_b};
  }
  return {};  // callers check that both buses are open
}

}  // namespace mrac::can::testing
