#pragma once
/// The logic of one simulated CiA 402 drive node, as the arm simulator runs it: NMT slave,
/// heartbeat producer and consumer, expedited SDO server, PDOs, EMCY, the CiA 402 state machine,
/// the quick-stop ramp, the holding brake and the drive's own fault checks.
/// Pure: no sockets and no clocks; time comes in as `now_ns` (any monotonic origin).
/// In namespace mrac::drive, with the codecs and the CiA 402 state machine it is built on.
///
/// Per control period the caller (services/arm_sim) does:
///   handle() every received frame (SYNC is the caller's: it starts the period),
///   tick(now) for the CANopen timers, then integrates the physics with voltage_v() and
///   brake_engaged(), then on_sync(measurement, now) for the TPDOs, and sends tx_frames().
/// With no SYNC it keeps calling tick() and measure().
#include <cstdint>
#include <limits>
#include <span>

#include "mrac/common/error.hpp"
#include "mrac/drive/cia301.hpp"
#include "mrac/drive/cia402.hpp"
#include "mrac/drive/drive_params.hpp"
#include "mrac/drive/pdo.hpp"
#include "mrac/drive/rx_counters.hpp"
#include "mrac/drive/sdo.hpp"
#include "mrac/drive_sim/frame_buffer.hpp"

namespace mrac::drive {

struct SimulatedDriveConfig {
  std::uint8_t node_id = 1;  ///< 1-127 (1-4 with the packed mapping); joint n is node n
  Mapping mapping = Mapping::kDefault;
  DriveParams params{};
  std::uint32_t encoder_resolution_udeg_per_count = 3500;  ///< object 0x2000
  std::int32_t position_min_counts = std::numeric_limits<std::int32_t>::min();
  std::int32_t position_max_counts = std::numeric_limits<std::int32_t>::max();
  /// The motor's current limit. A current of at least 99 % of it counts as "at the limit".
  double current_limit_a = 1.0;
  /// Identity 0x1018: revision (sub 3) and serial number (sub 4); 0 = derived from the node id.
  std::uint32_t revision_number = 1;
  std::uint32_t serial_number = 0;
};

/// What the joint's encoder and motor show, sampled by the simulator.
struct MotorSample {
  std::int32_t position_counts = 0;
  double velocity_counts_s = 0.0;
  double voltage_v = 0.0;  ///< applied at the motor terminals
  double current_a = 0.0;
};

inline constexpr double kAtCurrentLimitFraction = 0.99;

class SimulatedDrive {
 public:
  static constexpr std::size_t kTxCapacity = 16;

  /// Validates the configuration. The drive starts initialising; the first tick() boots it.
  static Result<SimulatedDrive> create(const SimulatedDriveConfig& config);

  /// Consumes NMT, this node's SDO requests and RPDOs, and the heartbeat it monitors; counts
  /// everything else as ignored or bad by kind.
  /// Real-time: no allocation, locks or I/O.
  RxResult handle(const CanFrame& frame, std::int64_t now_ns) noexcept;

  /// Boots the node on the first call; runs the heartbeat producer and consumer, completes a
  /// fault reaction and advances the quick-stop ramp.
  /// Real-time: no allocation, locks or I/O.
  void tick(std::int64_t now_ns) noexcept;

  /// The earliest time at which tick() has work: the next heartbeat to produce or the
  /// consumer timeout; `now_ns` while it has work on every call (a boot, a fault reaction, a
  /// quick-stop ramp); INT64_MAX when nothing is due. A caller may sleep until then.
  /// Real-time: no allocation, locks or I/O.
  std::int64_t next_timer_ns(std::int64_t now_ns) const noexcept;

  /// Takes a new sample (for 0x6064 and the TPDOs) and checks the position limits and the
  /// over-current time.
  /// Real-time: no allocation, locks or I/O.
  void measure(const MotorSample& measurement, std::int64_t now_ns) noexcept;

  /// measure(), then TPDO1 and TPDO2 (packed: one TPDO) when NMT operational.
  /// Real-time: no allocation, locks or I/O.
  void on_sync(const MotorSample& measurement, std::int64_t now_ns) noexcept;

  /// Frames produced since clear_tx_frames(), in order.
  std::span<const CanFrame> tx_frames() const noexcept { return tx_.frames(); }
  void clear_tx_frames() noexcept { tx_.clear(); }
  /// Frames lost because the outbox was full (kTxCapacity between two clears).
  std::uint64_t tx_dropped() const noexcept { return tx_.dropped(); }

  /// The voltage to apply: the command in Operation enabled, the ramp in Quick stop active,
  /// 0 V otherwise.
  double voltage_v() const noexcept { return applied_voltage_v_; }
  /// Engaged unless the drive controls the motor: Operation enabled, or a quick-stop ramp
  /// still running (a Cat 1 stop).
  bool brake_engaged() const noexcept;

  std::uint8_t node_id() const noexcept { return config_.node_id; }
  NmtState nmt_state() const noexcept { return nmt_state_; }
  DriveState state() const noexcept { return state_; }
  std::uint16_t statusword() const noexcept;
  std::uint8_t error_register() const noexcept { return error_register_; }
  std::uint16_t last_emcy_code() const noexcept { return last_emcy_code_; }
  /// True while the heartbeat consumer watches a node (after its first heartbeat).
  bool heartbeat_monitoring() const noexcept { return monitoring_; }
  const RxCounters& rx_counters() const noexcept { return rx_; }

 private:
  explicit SimulatedDrive(const SimulatedDriveConfig& config) noexcept;

  void boot(std::int64_t now_ns) noexcept;
  void reset_communication() noexcept;
  void reset_application() noexcept;
  RxResult handle_nmt(const CanFrame& frame, std::int64_t now_ns) noexcept;
  RxResult handle_sdo(const CanFrame& frame, std::int64_t now_ns) noexcept;
  RxResult handle_rpdo(const CanFrame& frame, std::int64_t now_ns) noexcept;
  RxResult handle_heartbeat(const CanFrame& frame, std::int64_t now_ns) noexcept;
  RxResult malformed_rpdo(DecodeStatus status) noexcept;
  void apply_controlword(std::uint16_t controlword, std::int64_t now_ns) noexcept;
  void apply_voltage(std::int16_t voltage_mv) noexcept;
  void apply_command(DriveCommand command, std::int64_t now_ns) noexcept;
  void enter_state(DriveState state, std::int64_t now_ns) noexcept;
  void connection_lost(std::uint16_t emcy_code, std::int64_t now_ns) noexcept;
  void raise_fault(std::uint16_t emcy_code, std::uint8_t error_bits) noexcept;
  void send_emcy(std::uint16_t code) noexcept;
  void send(const CanFrame& frame) noexcept { tx_.push(frame); }
  void run_quick_stop_ramp(std::int64_t now_ns) noexcept;
  void check_position(std::int32_t position_counts) noexcept;
  void check_current(double current_a, std::int64_t now_ns) noexcept;

  // Object dictionary (simulated_drive_sdo.cpp).
  SdoAbortCode read_object(std::uint16_t index, std::uint8_t sub_index, std::uint32_t& value,
                           std::uint8_t& size_bytes) const noexcept;
  SdoAbortCode write_object(std::uint16_t index, std::uint8_t sub_index, std::uint32_t value,
                            std::uint8_t size_bytes, std::int64_t now_ns) noexcept;
  SdoAbortCode write_consumer_heartbeat(std::uint32_t value) noexcept;

  SimulatedDriveConfig config_;
  FrameBuffer<kTxCapacity> tx_;
  RxCounters rx_;

  // CiA 301
  NmtState nmt_state_ = NmtState::kBootUp;
  std::uint16_t heartbeat_producer_ms_ = 0;  // 0x1017
  std::int64_t next_heartbeat_ns_ = 0;
  std::uint32_t consumer_heartbeat_ = 0;  // 0x1016 sub 1: node << 16 | ms
  bool monitoring_ = false;
  std::int64_t last_consumed_heartbeat_ns_ = 0;
  std::uint8_t error_register_ = 0;
  std::uint16_t last_emcy_code_ = 0;

  // CiA 402
  AbortConnectionOption abort_connection_option_ = AbortConnectionOption::kQuickStop;  // 0x6007
  QuickStopOption quick_stop_option_ = QuickStopOption::kQuickStopRamp;                // 0x605A
  DriveState state_ = DriveState::kNotReadyToSwitchOn;
  std::uint16_t last_controlword_ = 0;
  std::int16_t target_voltage_mv_ = 0;
  bool voltage_limited_ = false;
  double applied_voltage_v_ = 0.0;
  std::int64_t quick_stop_start_ns_ = 0;
  double quick_stop_start_v_ = 0.0;

  // Drive-side fault checks
  MotorSample measurement_{};
  bool position_inside_ = true;
  std::int64_t at_current_limit_since_ns_ = -1;
};

}  // namespace mrac::drive
