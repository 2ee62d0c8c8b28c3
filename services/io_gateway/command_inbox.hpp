#pragma once
/// JointCommands arriving on the DDS listener thread, handed to the cycle thread lock-free:
/// one atomic word per joint packs the answered seq and the voltage in mV. Only a writer of the
/// joint's controller participant ("mrac-joint-N") may command joint N: any other writer is
/// rejected and counted, never a fault. The first controller writer owns the joint; a second
/// one while the owner is alive is a fault (second_controller()); a silent owner may be
/// replaced (a restarted controller). A joint with a standby controller ("mrac-joint-N-backup")
/// has two roles: JointCommand's EXCLUSIVE ownership lets DDS deliver only the strongest alive
/// writer, and a change of owner between the primary and the backup is a switch (counted and
/// reported), never a fault; two writers of one role still are.
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>

#include "mrac/msg/wire.hpp"
#include "mrac/rt/wake_signal.hpp"

namespace mrac::gateway {

enum class CommandVerdict : std::uint8_t {
  kAccepted,
  kBadJoint,
  kNonFinite,
  kOutOfRange,
  kNotOwner,     ///< a second controller writer while the owner is alive
  kPastCycle,    ///< for a cycle before the one awaited now (an answer that came too late)
  kFutureCycle,  ///< for a cycle after the one awaited now
  kForeign,      ///< not from the joint's controller participant
};

/// Which controller of a joint a JointCommand came from.
enum class CommandSource : std::uint8_t {
  kForeign,  ///< neither the joint's controller nor its configured backup
  kPrimary,  ///< participant "mrac-joint-N"
  kBackup,   ///< participant "mrac-joint-N-backup" (standby)
};

/// The joint's active command writer, as reported in GatewayStatus (DriveStatus).
struct OwnerReport {
  std::uint8_t active = 0;          ///< 0 none yet, 1 primary, 2 backup
  std::uint64_t switches = 0;       ///< changes between primary and backup
  std::int64_t last_switch_ns = 0;  ///< monotonic time of the last switch, 0 = never
};

struct InboxCounters {
  std::uint64_t accepted = 0, bad_joint = 0, non_finite = 0, out_of_range = 0, not_owner = 0,
                past_cycle = 0, future_cycle = 0, foreign = 0;
};

class CommandInbox {
 public:
  static constexpr int kJoints = wire::kJointCount;
  /// Until set_owner_timeout_ns().
  static constexpr std::int64_t kDefaultOwnerTimeout_ns = 100'000'000;

  /// The cycle whose commands are awaited now.
  void open_cycle(std::uint64_t seq) noexcept {
    current_seq_.store(seq, std::memory_order_release);
  }

  /// Listener thread. `from_controller`: the writer's participant is joint `joint_id`'s
  /// controller. Real-time: no allocation or locks.
  CommandVerdict offer(std::uint32_t joint_id, std::uint64_t seq, double voltage_v,
                       std::uint64_t writer_id, bool from_controller,
                       std::int64_t now_ns) noexcept {
    return offer(joint_id, seq, voltage_v, writer_id,
                 from_controller ? CommandSource::kPrimary : CommandSource::kForeign, now_ns);
  }
  /// Listener thread, with the writer's role. Real-time: no allocation or locks.
  CommandVerdict offer(std::uint32_t joint_id, std::uint64_t seq, double voltage_v,
                       std::uint64_t writer_id, CommandSource source, std::int64_t now_ns) noexcept;

  /// The command of `joint_index` for `seq`, in mV, if it arrived. Cycle thread.
  bool take(int joint_index, std::uint64_t seq, std::int16_t& voltage_mv) const noexcept;
  /// True when every joint's command for `seq` arrived.
  bool complete(std::uint64_t seq) const noexcept;

  /// Notified once per cycle, by the offer() that completes it (not once per command).
  rt::WakeSignal& signal() noexcept { return signal_; }
  InboxCounters counters(int joint_index) const noexcept;
  /// True when a second controller writer commanded `joint_index` while its owner was alive
  /// since the last call. Cycle thread.
  bool take_second_controller(int joint_index) noexcept {
    return slots_[static_cast<std::size_t>(joint_index)].second_owner.exchange(
        false, std::memory_order_acq_rel);
  }
  /// The joint's active writer and its switches. Any thread.
  OwnerReport owner_report(int joint_index) const noexcept;
  /// An owner silent this long may be replaced by a new writer (a restarted controller).
  void set_owner_timeout_ns(std::int64_t ns) noexcept { owner_timeout_ns_ = ns; }

 private:
  struct Slot {
    std::atomic<std::uint64_t> packed{0};  // seq << 16 | uint16(mV)
    std::atomic<std::uint64_t> owner{0};
    std::atomic<std::int64_t> owner_seen_ns{0};
    std::atomic<bool> second_owner{false};
    std::atomic<std::uint8_t> owner_source{0};  // CommandSource of `owner`
    std::atomic<std::uint64_t> switches{0};
    std::atomic<std::int64_t> last_switch_ns{0};
    std::array<std::atomic<std::uint64_t>, 8> counts{};
  };
  void count(Slot& slot, CommandVerdict verdict) noexcept {
    slot.counts[static_cast<std::size_t>(verdict)].fetch_add(1, std::memory_order_relaxed);
  }

  std::array<Slot, kJoints> slots_{};
  std::atomic<std::uint64_t> current_seq_{0};
  std::int64_t owner_timeout_ns_ = kDefaultOwnerTimeout_ns;
  rt::WakeSignal signal_;
};

}  // namespace mrac::gateway
