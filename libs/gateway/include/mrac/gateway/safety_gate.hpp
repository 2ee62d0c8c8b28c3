#pragma once
/// What the gateway does with the supervisor's verdict (docs/safety.md, "How the gateway
/// executes a stop"). Only the supervisor's SafetyState counts; a stop is latched here too,
/// and only a reset that the gateway itself saw, followed by RUNNING, lifts it: a bare RUNNING
/// sample never does. The gateway's own faults (drive parameters, a second controller, a
/// foreign SafetyState writer, ...) latch the same way. Pure: time comes in as an argument.
#include <cstdint>

#include "mrac/safety/safety_types.hpp"

namespace mrac::gateway {

/// How the drives are driven this cycle.
enum class Mode : std::uint8_t { kHold, kRun, kStopCat0, kStopCat1, kStopCat2, kNoSafety };

struct SafetyGateConfig {
  std::int64_t safety_timeout_ns = 200'000'000;  ///< no SafetyState this long: stop
  /// A reset lets the next RUNNING through for this long after it arrived.
  std::int64_t reset_window_ns = 5'000'000'000;
};

/// The latest SafetyState of the supervisor's writer, as the listener left it.
struct SafetyInput {
  std::int64_t received_ns = 0;  ///< monotonic; 0 = none yet
  safety::SafetyStateId state = safety::SafetyStateId::kInit;
  safety::StopCategory category = safety::StopCategory::kNone;
  /// SafetyState samples from any other writer, since start (each one is a fault).
  std::uint64_t foreign_samples = 0;
  /// The latest fresh reset request the gateway received (0 = none) and when (monotonic).
  std::uint64_t reset_id = 0;
  std::int64_t reset_received_ns = 0;
};

class SafetyGate {
 public:
  explicit SafetyGate(const SafetyGateConfig& config) : config_(config) {}

  /// A fault of the gateway's own: latched until a reset. The first cause stays.
  void raise(safety::Reason reason, int joint) noexcept;
  /// The mode for this cycle. Real-time: no allocation.
  Mode step(const SafetyInput& in, std::int64_t now_ns) noexcept;

  bool latched() const noexcept { return latched_; }
  safety::Reason fault_reason() const noexcept { return fault_; }
  int fault_joint() const noexcept { return fault_joint_; }
  /// True once a reset was seen and not yet followed by RUNNING (within the window).
  bool reset_armed(std::int64_t now_ns) const noexcept;

 private:
  static Mode stop_mode(safety::StopCategory category) noexcept;

  SafetyGateConfig config_;
  bool latched_ = false;
  Mode latched_mode_ = Mode::kStopCat1;
  safety::Reason fault_ = safety::Reason::kNone;
  int fault_joint_ = 0;
  std::uint64_t foreign_seen_ = 0;
  std::uint64_t reset_handled_ = 0;
  std::int64_t reset_at_ns_ = 0;
  bool reset_pending_ = false;
};

}  // namespace mrac::gateway
