#pragma once
/// A single-writer, multi-reader slot for a small trivially copyable value: the writer never
/// waits, a reader retries while a write is in progress. Real-time: no locks or allocation.
#include <atomic>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace mrac::rt {

template <class T>
class Seqlock {
  static_assert(std::is_trivially_copyable_v<T>);

 public:
  void store(const T& value) noexcept {
    const std::uint32_t v = version_.load(std::memory_order_relaxed);
    version_.store(v + 1, std::memory_order_relaxed);  // odd: write in progress
    std::atomic_thread_fence(std::memory_order_release);
    std::memcpy(static_cast<void*>(&value_), &value, sizeof(T));
    std::atomic_thread_fence(std::memory_order_release);
    version_.store(v + 2, std::memory_order_release);
  }

  /// A consistent copy (spins only while a store is in progress).
  T load() const noexcept {
    T out;
    while (true) {
      const std::uint32_t before = version_.load(std::memory_order_acquire);
      if ((before & 1U) != 0) {
        continue;
      }
      std::memcpy(static_cast<void*>(&out), &value_, sizeof(T));
      std::atomic_thread_fence(std::memory_order_acquire);
      if (version_.load(std::memory_order_relaxed) == before) {
        return out;
      }
    }
  }

  /// False until the first store.
  bool written() const noexcept { return version_.load(std::memory_order_acquire) != 0; }

 private:
  std::atomic<std::uint32_t> version_{0};
  T value_{};
};

}  // namespace mrac::rt
