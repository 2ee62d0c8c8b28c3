#pragma once
/// The pure per-cycle logic of mrac-arm-sim: the libs/sim arm behind four simulated CiA 402
/// drives (node n = joint n). No sockets and no clocks: frames and `now_ns` come in, frames go
/// out. One SYNC is one control period (docs/can-protocol.md).
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "mrac/common/error.hpp"
#include "mrac/drive/drive_params.hpp"
#include "mrac/drive_sim/simulated_drive.hpp"
#include "mrac/sim/arm.hpp"
#include "mrac/sim/arm_model.hpp"

namespace mrac::arm_sim {

inline constexpr int kDriveCount = sim::kJointCount;
/// Every drive's outbox at once: what take_tx() may return.
inline constexpr std::size_t kMaxTxFrames = kDriveCount * drive::SimulatedDrive::kTxCapacity;

/// Received frames, each counted once for the whole node (not once per drive).
struct FrameCounts {
  std::uint64_t frames = 0;
  std::uint64_t syncs = 0;
  std::uint64_t accepted = 0;  ///< consumed by at least one drive
  std::uint64_t ignored = 0;   ///< well-formed, but nothing here consumes it (unknown id, ...)
  std::uint64_t not_classic = 0;
  std::uint64_t wrong_dlc = 0;
  std::uint64_t bad_content = 0;

  std::uint64_t bad() const noexcept { return not_classic + wrong_dlc + bad_content; }
};

struct CoreConfig {
  sim::ArmModel arm{};
  std::array<drive::SimulatedDriveConfig, kDriveCount> drives{};
  double period_s = 0.01;  ///< the control period: physics per SYNC
};

/// The drives' configuration from the robot file: encoder resolution (0x2000, µdeg/count),
/// the position window in counts and the current limit from `arm:`, the rest from `drives:`.
/// The position window is the joint limits less one count, so that a joint resting on its hard
/// stop (where the encoder reads the limit) is outside it. Errors name the joint and key.
Result<CoreConfig> make_core_config(const sim::ArmModel& arm, const drive::DriveParams& drives,
                                    drive::Mapping mapping, double rate_hz);

/// What handle() did with one frame.
enum class FrameOutcome : std::uint8_t {
  kSync,  ///< a valid SYNC: the caller runs sync() now
  kAccepted,
  kIgnored,
  kNotClassic,
  kWrongDlc,
  kBadContent,
};

class ArmSimCore {
 public:
  /// Validates every drive configuration and the period.
  static Result<ArmSimCore> create(const CoreConfig& config);

  /// Counts the frame and gives every non-SYNC frame to every drive.
  /// Real-time: no allocation, locks or I/O.
  FrameOutcome handle(const drive::CanFrame& frame, std::int64_t now_ns) noexcept;

  /// The drives' CANopen timers (boot, heartbeats, consumer timeout, quick-stop ramp). Call it
  /// often on the wall clock (every few milliseconds), SYNC or not.
  /// Real-time: no allocation, locks or I/O.
  void tick(std::int64_t now_ns) noexcept;
  /// The earliest SimulatedDrive::next_timer_ns() of the drives: tick() has nothing to do
  /// before then. Real-time: no allocation, locks or I/O.
  std::int64_t next_timer_ns(std::int64_t now_ns) const noexcept;

  /// One control period on SYNC: integrates the period just ended with the voltage each drive
  /// applies and its brake, samples the encoders, and queues TPDO1/TPDO2 of every drive.
  /// Velocity actual is the count difference over the period, in counts/s.
  /// Real-time: no allocation, locks or I/O.
  void sync(std::int64_t now_ns) noexcept;

  /// One control period without SYNC (free-running): the same physics and drive checks, no
  /// TPDOs. Real-time: no allocation, locks or I/O.
  void free_run(std::int64_t now_ns) noexcept;

  /// Makes drive `node_id` (1-4) fault as after a malformed RPDO: EMCY 0x8210 and Fault. Only
  /// in NMT operational; returns whether the fault was raised (for fault injection).
  bool inject_pdo_fault(std::uint8_t node_id, std::int64_t now_ns) noexcept;
  /// Another SDO client sets drive `node_id`'s 0x6007 to 0 ("no action" on a lost master), as
  /// the outside probe did; its answer goes out on the bus. False when the drive refused it.
  bool inject_parameter_change(std::uint8_t node_id, std::int64_t now_ns) noexcept;

  /// Moves every drive's queued frames to `out` (node order) and clears the outboxes. Returns
  /// the number written; frames that do not fit stay queued.
  /// Real-time: no allocation, locks or I/O.
  std::size_t take_tx(std::span<drive::CanFrame> out) noexcept;

  const drive::SimulatedDrive& drive(int index) const noexcept {
    return drives_[static_cast<std::size_t>(index)];
  }
  const sim::Arm& arm() const noexcept { return arm_; }
  const FrameCounts& counts() const noexcept { return counts_; }
  /// Periods integrated on SYNC and free-running.
  std::uint64_t sync_periods() const noexcept { return sync_periods_; }
  std::uint64_t free_run_periods() const noexcept { return free_run_periods_; }
  /// Frames the drives' outboxes lost (full between two take_tx()).
  std::uint64_t tx_overflows() const noexcept;
  double period_s() const noexcept { return period_s_; }

 private:
  ArmSimCore(const CoreConfig& config, std::vector<drive::SimulatedDrive> drives);

  /// Integrates one period and returns each joint's measurement.
  std::array<drive::MotorSample, kDriveCount> step_physics() noexcept;

  sim::Arm arm_;
  std::vector<drive::SimulatedDrive> drives_;  // kDriveCount, sized before the first cycle
  double period_s_;
  std::array<std::int32_t, kDriveCount> previous_counts_{};
  FrameCounts counts_;
  std::uint64_t sync_periods_ = 0;
  std::uint64_t free_run_periods_ = 0;
};

}  // namespace mrac::arm_sim
