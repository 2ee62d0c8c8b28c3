#pragma once
/// How long mrac-arm-sim waits for SYNC before it free-runs the physics in real time on the
/// drives' outputs (docs/can-protocol.md, "SYNC timeout"). Pure: the state comes in.
#include <cstdint>

namespace mrac::arm_sim {

struct SyncTimeoutConfig {
  std::int64_t sync_timeout_ns = 100'000'000;  ///< real time: no SYNC this long (drives: YAML)
  /// Lock-step: SYNC comes when the gateway's cycle is complete, however long that takes.
  bool lockstep = false;
  /// Lock-step: no SYNC this long while the drives still hear the master (wall-clock backstop).
  std::int64_t lockstep_backstop_ns = 2'000'000'000;
};

/// How long SYNC may stay away before the physics free-runs.
/// - Real time, and before the first SYNC: `sync_timeout_ns`.
/// - Lock-step after the first SYNC: a gap is the gateway waiting for its cycle, and the
///   simulated time waits with it, for `lockstep_backstop_ns` at most; but once the master is
///   lost (a drive's heartbeat consumer timed out since the last SYNC: the gateway is dead, and
///   the drives apply 0x6007), `sync_timeout_ns` again, so that the physics shows the reaction.
/// Real-time: no allocation, locks or I/O.
constexpr std::int64_t sync_quiet_allowed_ns(const SyncTimeoutConfig& config, bool seen_sync,
                                             bool master_lost) noexcept {
  if (!config.lockstep || !seen_sync || master_lost) {
    return config.sync_timeout_ns;
  }
  return config.lockstep_backstop_ns;
}

}  // namespace mrac::arm_sim
