#include "command_inbox.hpp"

namespace mrac::gateway {

CommandVerdict CommandInbox::offer(std::uint32_t joint_id, std::uint64_t seq, double voltage_v,
                                   std::uint64_t writer_id, CommandSource source,
                                   std::int64_t now_ns) noexcept {
  if (joint_id < 1 || joint_id > kJoints) {
    count(slots_[0], CommandVerdict::kBadJoint);
    return CommandVerdict::kBadJoint;
  }
  Slot& slot = slots_[joint_id - 1];
  const auto reject = [&](CommandVerdict v) {
    count(slot, v);
    return v;
  };
  if (source == CommandSource::kForeign) {
    return reject(CommandVerdict::kForeign);
  }
  if (!std::isfinite(voltage_v)) {
    return reject(CommandVerdict::kNonFinite);
  }
  if (std::abs(voltage_v) > wire::kMaxVoltage_v + wire::kVoltageTolerance_v) {
    return reject(CommandVerdict::kOutOfRange);
  }
  std::uint64_t owner = slot.owner.load(std::memory_order_relaxed);
  if (owner != writer_id) {
    const bool owner_gone =
        owner == 0 ||
        now_ns - slot.owner_seen_ns.load(std::memory_order_relaxed) > owner_timeout_ns_;
    const auto owner_source =
        static_cast<CommandSource>(slot.owner_source.load(std::memory_order_relaxed));
    // DDS hands an instance between the primary and the backup (EXCLUSIVE ownership): the
    // owner's role changed, so this is the standby taking over (or the primary back).
    const bool role_switch = owner != 0 && owner_source != source;
    if (!owner_gone && !role_switch) {
      slot.second_owner.store(true, std::memory_order_release);
      return reject(CommandVerdict::kNotOwner);
    }
    if (role_switch) {
      slot.switches.fetch_add(1, std::memory_order_relaxed);
      slot.last_switch_ns.store(now_ns, std::memory_order_relaxed);
    }
    slot.owner.store(writer_id, std::memory_order_relaxed);
    slot.owner_source.store(static_cast<std::uint8_t>(source), std::memory_order_relaxed);
  }
  slot.owner_seen_ns.store(now_ns, std::memory_order_relaxed);
  const std::uint64_t current = current_seq_.load(std::memory_order_acquire);
  if (seq < current) {
    return reject(CommandVerdict::kPastCycle);
  }
  if (seq > current) {
    return reject(CommandVerdict::kFutureCycle);
  }
  const auto mv = static_cast<std::int16_t>(std::lround(voltage_v * 1000.0));
  // seq_cst with complete()'s loads: of two listeners storing the last two commands at once,
  // at least one sees both, so the cycle's completion is never missed.
  slot.packed.store((seq << 16) | static_cast<std::uint16_t>(mv), std::memory_order_seq_cst);
  count(slot, CommandVerdict::kAccepted);
  // The cycle thread waits for all of the cycle's commands: one wake-up when the last one is
  // in, not one per command (docs/performance.md).
  if (complete(seq)) {
    signal_.notify();
  }
  return CommandVerdict::kAccepted;
}

bool CommandInbox::take(int joint_index, std::uint64_t seq,
                        std::int16_t& voltage_mv) const noexcept {
  const std::uint64_t packed =
      slots_[static_cast<std::size_t>(joint_index)].packed.load(std::memory_order_acquire);
  if ((packed >> 16) != seq) {
    return false;
  }
  voltage_mv = static_cast<std::int16_t>(static_cast<std::uint16_t>(packed & 0xFFFFU));
  return true;
}

bool CommandInbox::complete(std::uint64_t seq) const noexcept {
  for (const auto& slot : slots_) {
    if ((slot.packed.load(std::memory_order_seq_cst) >> 16) != seq) {
      return false;
    }
  }
  return true;
}

OwnerReport CommandInbox::owner_report(int joint_index) const noexcept {
  const Slot& slot = slots_[static_cast<std::size_t>(joint_index)];
  OwnerReport report;
  report.active = slot.owner.load(std::memory_order_relaxed) == 0
                      ? 0
                      : slot.owner_source.load(std::memory_order_relaxed);
  report.switches = slot.switches.load(std::memory_order_relaxed);
  report.last_switch_ns = slot.last_switch_ns.load(std::memory_order_relaxed);
  return report;
}

InboxCounters CommandInbox::counters(int joint_index) const noexcept {
  const auto& c = slots_[static_cast<std::size_t>(joint_index)].counts;
  return {c[0].load(), c[1].load(), c[2].load(), c[3].load(),
          c[4].load(), c[5].load(), c[6].load(), c[7].load()};
}

}  // namespace mrac::gateway
