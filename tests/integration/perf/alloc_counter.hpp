#pragma once
// Counts heap allocations (malloc, calloc, realloc, posix_memalign, aligned_alloc, and so
// every operator new) made by the calling thread while a CountAllocations is alive. Other
// threads (Fast DDS's own) are not counted.
#include <cstdint>

namespace mrac::test {

class CountAllocations {
 public:
  CountAllocations() noexcept;
  ~CountAllocations();
  CountAllocations(const CountAllocations&) = delete;
  CountAllocations& operator=(const CountAllocations&) = delete;
  /// Allocations on this thread since construction.
  std::uint64_t count() const noexcept;

 private:
  std::uint64_t start_;
};

}  // namespace mrac::test
