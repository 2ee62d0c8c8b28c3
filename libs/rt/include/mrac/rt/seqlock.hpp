#pragma once
/// A single-writer, multi-reader slot for a small trivially copyable value: the writer never
/// waits, a reader retries while a write is in progress. Real-time: no locks or allocation.
///
/// The value is held as 64-bit atomic words written with release and read with acquire
/// ordering, so that a reader racing a writer is well defined in the C++ memory model (no
/// plain memcpy of shared data) and no fence is needed, which ThreadSanitizer cannot follow.
/// On x86-64 these are plain moves.
#include <array>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace mrac::rt {

template <class T>
class Seqlock {
  static_assert(std::is_trivially_copyable_v<T>);
  static constexpr std::size_t kWords =
      (sizeof(T) + sizeof(std::uint64_t) - 1) / sizeof(std::uint64_t);

 public:
  void store(const T& value) noexcept {
    std::array<std::uint64_t, kWords> words{};
    std::memcpy(words.data(), &value, sizeof(T));
    const std::uint32_t v = version_.load(std::memory_order_relaxed);
    version_.store(v + 1, std::memory_order_relaxed);  // odd: write in progress
    for (std::size_t i = 0; i < kWords; ++i) {
      words_[i].store(words[i], std::memory_order_release);  // after the odd version
    }
    version_.store(v + 2, std::memory_order_release);
  }

  /// A consistent copy (spins only while a store is in progress).
  T load() const noexcept {
    std::array<std::uint64_t, kWords> words{};
    while (true) {
      const std::uint32_t before = version_.load(std::memory_order_acquire);
      if ((before & 1U) != 0) {
        continue;
      }
      for (std::size_t i = 0; i < kWords; ++i) {
        words[i] = words_[i].load(std::memory_order_acquire);  // before the second version load
      }
      if (version_.load(std::memory_order_relaxed) == before) {
        T out;
        std::memcpy(static_cast<void*>(&out), words.data(), sizeof(T));
        return out;
      }
    }
  }

  /// False until the first store.
  bool written() const noexcept { return version_.load(std::memory_order_acquire) != 0; }

 private:
  std::atomic<std::uint32_t> version_{0};
  std::array<std::atomic<std::uint64_t>, kWords> words_{};
};

}  // namespace mrac::rt
