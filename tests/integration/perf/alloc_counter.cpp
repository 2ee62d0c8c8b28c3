// The executable's malloc family interposes on glibc's and forwards to the __libc_ versions.
#include "alloc_counter.hpp"

#include <cstddef>

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* pointer, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
}

namespace {
thread_local std::uint64_t t_allocations = 0;
thread_local int t_active = 0;

inline void note() noexcept {
  if (t_active > 0) {
    ++t_allocations;
  }
}
}  // namespace

extern "C" {
void* malloc(std::size_t size) {
  note();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  note();
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, std::size_t size) {
  note();
  return __libc_realloc(pointer, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  note();
  return __libc_memalign(alignment, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  note();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  note();
  *out = __libc_memalign(alignment, size);
  return *out == nullptr ? 12 /* ENOMEM */ : 0;
}
}

namespace mrac::test {

CountAllocations::CountAllocations() noexcept : start_(t_allocations) { ++t_active; }
CountAllocations::~CountAllocations() { --t_active; }
std::uint64_t CountAllocations::count() const noexcept { return t_allocations - start_; }

}  // namespace mrac::test
