#pragma once
// Counts the heap allocations of a test program (Drake's LimitMalloc idea): it replaces the
// global operator new, so include it in exactly one file of the test executable. Read
// counted_allocations() before and after the code under test; the difference is what it
// allocated (every thread counts).
#include <atomic>
#include <cstdlib>
#include <new>

inline std::atomic<long> g_counted_allocations{0};

inline long counted_allocations() noexcept {
  return g_counted_allocations.load(std::memory_order_relaxed);
}

// NOLINTBEGIN(cppcoreguidelines-no-malloc): counting hooks must wrap malloc itself.
void* operator new(std::size_t size) {
  g_counted_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) {
    return p;
  }
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
// NOLINTEND(cppcoreguidelines-no-malloc)
