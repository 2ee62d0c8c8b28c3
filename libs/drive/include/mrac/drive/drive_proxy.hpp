#pragma once
/// Master side: what the gateway knows about one drive, from its TPDOs, heartbeats and EMCY,
/// and the controlword that moves it towards a requested state, one CiA 402 transition per
/// cycle. Pure and allocation-free.
#include <cstdint>
#include <optional>

#include "mrac/drive/cia301.hpp"
#include "mrac/drive/cia402.hpp"
#include "mrac/drive/pdo.hpp"
#include "mrac/drive/rx_counters.hpp"

namespace mrac::drive {

/// Where the master wants the drive to be.
enum class DriveRequest : std::uint8_t {
  kEnableOperation,   ///< Operation enabled, via shutdown, switch on, enable operation
  kDisableOperation,  ///< Switched on
  kShutdown,          ///< Ready to switch on
  kDisableVoltage,    ///< Switch on disabled
  kQuickStop,         ///< Quick stop active (or Switch on disabled once the ramp is done)
  kFaultReset,        ///< out of Fault, into Switch on disabled
};

/// The latest TPDO contents. Packed mapping: voltage and current are not transmitted (0).
struct DriveFeedback {
  std::uint16_t statusword = 0;
  std::int32_t position_counts = 0;
  std::int32_t velocity_counts_s = 0;
  std::int16_t voltage_mv = 0;
  std::int16_t current_ma = 0;
};

/// Per-TPDO reception over control cycles.
struct TpdoGap {
  std::uint32_t consecutive = 0;  ///< cycles in a row closed without this TPDO
  std::uint64_t missed = 0;       ///< all cycles closed without it
  std::uint64_t duplicates = 0;   ///< extra copies within one cycle
};

class DriveProxy {
 public:
  DriveProxy(std::uint8_t node_id, Mapping mapping) noexcept;

  /// Consumes this node's TPDOs, heartbeat and EMCY; everything else is kIgnored.
  /// Real-time: no allocation, locks or I/O.
  RxResult handle(const CanFrame& frame, std::int64_t now_ns) noexcept;

  /// Ends a control cycle (call once per SYNC, after its receive window): a mapped TPDO that
  /// did not arrive since the previous call counts as a gap.
  /// Real-time: no allocation, locks or I/O.
  void close_cycle() noexcept;

  /// The controlword to send this cycle for `request`, given the last state seen. Fault reset
  /// alternates 0x0080 and 0x0000 so that each attempt is a rising edge. An unknown state
  /// gives 0 (disable voltage). Remembered as last_controlword().
  /// Real-time: no allocation, locks or I/O.
  std::uint16_t next_controlword(DriveRequest request) noexcept;
  /// True when the last next_controlword() differs from the one before it. The packed mapping
  /// sends its controlword RPDO when this is true or the request is not reached yet.
  bool controlword_changed() const noexcept { return controlword_changed_; }
  std::uint16_t last_controlword() const noexcept { return last_controlword_; }
  /// True when the last state seen is where `request` leads.
  bool reached(DriveRequest request) const noexcept;

  std::uint8_t node_id() const noexcept { return node_id_; }
  /// The CiA 402 state of the last valid statusword; nullopt before the first TPDO.
  std::optional<DriveState> state() const noexcept { return state_; }
  /// The NMT state of the last heartbeat; nullopt before the first.
  std::optional<NmtState> nmt_state() const noexcept { return nmt_state_; }
  const DriveFeedback& feedback() const noexcept { return feedback_; }
  /// Time since the last heartbeat; nullopt before the first.
  std::optional<std::int64_t> heartbeat_age_ns(std::int64_t now_ns) const noexcept;
  /// Boot-up heartbeats seen: each one means the drive (re)started and lost its SDO settings.
  std::uint64_t boot_count() const noexcept { return boot_count_; }
  std::uint16_t last_emcy_code() const noexcept { return last_emcy_.error_code; }
  std::uint8_t last_error_register() const noexcept { return last_emcy_.error_register; }
  std::uint64_t emcy_count() const noexcept { return emcy_count_; }
  const TpdoGap& tpdo1_gap() const noexcept { return gaps_[0]; }
  const TpdoGap& tpdo2_gap() const noexcept { return gaps_[1]; }
  /// The longest current run of cycles without one of the mapped TPDOs.
  std::uint32_t gap_cycles() const noexcept;
  const RxCounters& rx_counters() const noexcept { return rx_; }

 private:
  RxResult handle_tpdo1(const CanFrame& frame) noexcept;
  RxResult handle_tpdo2(const CanFrame& frame) noexcept;
  RxResult handle_heartbeat(const CanFrame& frame, std::int64_t now_ns) noexcept;
  RxResult handle_emcy(const CanFrame& frame) noexcept;
  void mark_received(std::size_t tpdo) noexcept;
  std::uint16_t controlword_towards(DriveRequest request) const noexcept;

  std::uint8_t node_id_;
  Mapping mapping_;
  std::optional<DriveState> state_;
  std::optional<NmtState> nmt_state_;
  DriveFeedback feedback_{};
  std::int64_t last_heartbeat_ns_ = 0;
  std::uint64_t boot_count_ = 0;
  Emcy last_emcy_{};
  std::uint64_t emcy_count_ = 0;
  TpdoGap gaps_[2]{};
  bool received_[2]{};
  std::uint16_t last_controlword_ = 0;
  bool controlword_changed_ = false;
  RxCounters rx_;
};

}  // namespace mrac::drive
