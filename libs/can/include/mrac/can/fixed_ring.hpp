#pragma once
/// A fixed-capacity FIFO for the receive paths: storage is inside the object, nothing allocates.
#include <array>
#include <cstddef>

namespace mrac::can {

/// Single-threaded FIFO of at most N items. Real-time: no allocation, locks or I/O.
template <class T, std::size_t N>
class FixedRing {
  static_assert(N > 0);

 public:
  /// False (and nothing stored) when full.
  bool push(const T& item) noexcept {
    if (size_ == N) {
      return false;
    }
    items_[(head_ + size_) % N] = item;
    ++size_;
    return true;
  }

  /// False when empty.
  bool pop(T& item) noexcept {
    if (size_ == 0) {
      return false;
    }
    item = items_[head_];
    head_ = (head_ + 1) % N;
    --size_;
    return true;
  }

  /// The oldest item, or nullptr when empty.
  const T* front() const noexcept { return size_ == 0 ? nullptr : &items_[head_]; }

  void clear() noexcept { head_ = size_ = 0; }
  std::size_t size() const noexcept { return size_; }
  bool empty() const noexcept { return size_ == 0; }
  bool full() const noexcept { return size_ == N; }
  static constexpr std::size_t capacity() noexcept { return N; }

 private:
  std::array<T, N> items_{};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

}  // namespace mrac::can
