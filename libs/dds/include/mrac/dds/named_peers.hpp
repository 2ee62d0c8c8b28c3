#pragma once
/// The discovered participants that carry one name (e.g. "mrac-supervisor"), readable from the
/// sample path without locks. It is how a reader tells the writer it expects from any other
/// writer on the topic until DDS Security authenticates identities (docs/safety.md, threats).
/// A name is not a proof: a participant can claim any name. What a second claimant gets is
/// detected (two alive participants of one name), not prevented.
#include <array>
#include <atomic>
#include <cstdint>
#include <string>

namespace mrac::dds {

/// A participant's GUID prefix folded into 64 bits (FNV-1a); 0 is never returned.
std::uint64_t participant_key(const std::uint8_t* guid_prefix12) noexcept;

class NamedPeers {
 public:
  /// More alive participants of one name than this are counted, not stored.
  static constexpr std::size_t kSlots = 32;

  /// `name` empty: every participant (Participant::known_peers()).
  explicit NamedPeers(std::string name) : name_(std::move(name)) {}
  NamedPeers(const NamedPeers&) = delete;
  NamedPeers& operator=(const NamedPeers&) = delete;

  const std::string& name() const noexcept { return name_; }
  /// Discovery thread (serialised by the participant): a participant of `name()` appeared
  /// (`alive`) or left.
  void update(std::uint64_t key, bool alive) noexcept;
  /// Real-time: whether the participant `key` (participant_key of a writer's GUID prefix) is
  /// an alive participant of this name.
  bool contains(std::uint64_t key) const noexcept;
  /// Alive participants of this name now.
  int alive() const noexcept { return alive_.load(std::memory_order_acquire); }

 private:
  std::string name_;
  std::array<std::atomic<std::uint64_t>, kSlots> keys_{};
  std::atomic<int> alive_{0};
  std::atomic<bool> overflow_{false};  ///< one beyond kSlots was seen (sticky)
};

}  // namespace mrac::dds
