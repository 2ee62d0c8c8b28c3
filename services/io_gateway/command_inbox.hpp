#pragma once
/// JointCommands arriving on the DDS listener thread, handed to the cycle thread lock-free:
/// one atomic word per joint packs the answered seq and the voltage in mV. The first writer of
/// a joint owns it; another writer is rejected while the owner is alive (issue 6).
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>

#include "mrac/rt/wake_signal.hpp"

namespace mrac::gateway {

enum class CommandVerdict : std::uint8_t { kAccepted, kBadJoint, kNonFinite, kOutOfRange, kNotOwner, kStale, kFuture };

struct InboxCounters {
  std::uint64_t accepted = 0, bad_joint = 0, non_finite = 0, out_of_range = 0, not_owner = 0,
                stale = 0, future = 0;
};

class CommandInbox {
 public:
  static constexpr int kJoints = 4;

  /// The cycle whose commands are awaited now.
  void open_cycle(std::uint64_t seq) noexcept { current_seq_.store(seq, std::memory_order_release); }

  /// Listener thread. Real-time: no allocation or locks.
  CommandVerdict offer(std::uint32_t joint_id, std::uint64_t seq, double voltage_v,
                       std::uint64_t writer_id, std::int64_t now_ns) noexcept;

  /// The command of `joint_index` for `seq`, in mV, if it arrived. Cycle thread.
  bool take(int joint_index, std::uint64_t seq, std::int16_t& voltage_mv) const noexcept;
  /// True when every joint's command for `seq` arrived.
  bool complete(std::uint64_t seq) const noexcept;

  rt::WakeSignal& signal() noexcept { return signal_; }
  InboxCounters counters(int joint_index) const noexcept;
  /// An owner silent this long may be replaced by a new writer (a restarted controller).
  void set_owner_timeout_ns(std::int64_t ns) noexcept { owner_timeout_ns_ = ns; }

 private:
  struct Slot {
    std::atomic<std::uint64_t> packed{0};  // seq << 16 | uint16(mV)
    std::atomic<std::uint64_t> owner{0};
    std::atomic<std::int64_t> owner_seen_ns{0};
    std::array<std::atomic<std::uint64_t>, 7> counts{};
  };
  void count(Slot& slot, CommandVerdict verdict) noexcept {
    slot.counts[static_cast<std::size_t>(verdict)].fetch_add(1, std::memory_order_relaxed);
  }

  std::array<Slot, kJoints> slots_{};
  std::atomic<std::uint64_t> current_seq_{0};
  std::int64_t owner_timeout_ns_ = 100'000'000;
  rt::WakeSignal signal_;
};

}  // namespace mrac::gateway
