#include "mrac/dds/named_peers.hpp"

namespace mrac::dds {

std::uint64_t participant_key(const std::uint8_t* guid_prefix12) noexcept {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (int i = 0; i < 12; ++i) {
    hash = (hash ^ guid_prefix12[i]) * 0x100000001b3ULL;
  }
  return hash == 0 ? 1 : hash;
}

void NamedPeers::update(std::uint64_t key, bool alive) noexcept {
  std::atomic<std::uint64_t>* free_slot = nullptr;
  bool held = false;
  for (auto& slot : keys_) {
    const std::uint64_t value = slot.load(std::memory_order_relaxed);
    if (value == key) {
      held = true;
      if (!alive) {
        slot.store(0, std::memory_order_release);
      }
    } else if (value == 0 && free_slot == nullptr) {
      free_slot = &slot;
    }
  }
  if (alive && !held) {
    if (free_slot != nullptr) {
      free_slot->store(key, std::memory_order_release);
    } else {
      overflow_.store(true, std::memory_order_release);  // still counted as one more
    }
  }
  int count = overflow_.load(std::memory_order_relaxed) ? 1 : 0;
  for (const auto& slot : keys_) {
    count += slot.load(std::memory_order_relaxed) != 0 ? 1 : 0;
  }
  alive_.store(count, std::memory_order_release);
}

bool NamedPeers::contains(std::uint64_t key) const noexcept {
  for (const auto& slot : keys_) {
    if (slot.load(std::memory_order_acquire) == key) {
      return true;
    }
  }
  return false;
}

}  // namespace mrac::dds
