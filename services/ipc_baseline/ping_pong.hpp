#pragma once
/// Two-process ping-pong baselines: the parent pings once per period and measures the round
/// trip; a forked child echoes. Payload: one serialized JointState (kPayloadBytes).
#include <cstdint>
#include <string>
#include <vector>

#include "mrac/common/error.hpp"
#include "mrac/service/options.hpp"

namespace mrac::ipc {

/// CDR size of one JointState sample with its encapsulation header.
inline constexpr std::size_t kPayloadBytes = 80;

struct PingPongConfig {
  double rate_hz = 1000.0;
  std::uint64_t count = 5000;  ///< timed round trips after warm-up
  std::uint64_t warmup = 200;
  int ping_cpu = -1;  ///< -1 = not pinned
  int pong_cpu = -1;
  std::int64_t timeout_ns = 100'000'000;  ///< a round trip longer than this is lost
  /// DDS: ping-pong GatewayStatus (unkeyed, plain, about 330 bytes of CDR) instead of JointState
  /// (keyed), the probe for data-sharing, which Fast DDS 2.9 refuses for keyed types.
  bool unkeyed_probe = false;
  /// DDS: the ping side waits on a WaitSet and takes the echo itself instead of a listener.
  bool waitset = false;
};

struct PingPongResult {
  std::vector<std::int64_t> rtt_ns;  ///< one per timed round trip that came back
  std::uint64_t lost = 0;
};

/// Unix datagram socketpair between the two processes.
Result<PingPongResult> run_uds(const PingPongConfig& config);

/// Fast DDS with the project's profile (service options) and a listener on each side.
/// `loop_qos`: the loop preset with its deadline and lease; else the status preset (plain).
Result<PingPongResult> run_dds(const PingPongConfig& config, const service::CommonOptions& common,
                               bool loop_qos);

/// Pins the calling process to `cpu` (>= 0); returns a warning or "".
std::string pin_to(int cpu);

}  // namespace mrac::ipc
