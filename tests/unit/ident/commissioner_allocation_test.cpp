// Zero allocations in JointCommissioner::step(), the per-cycle call of the in-process and the
// live commissioning: a replaced global operator new counts what is allocated while counting.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cstdlib>
#include <new>

#include "mrac/ident/joint_commissioner.hpp"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
  }
  void* pointer = std::malloc(size == 0 ? 1 : size);
  if (pointer == nullptr) {
    throw std::bad_alloc();
  }
  return pointer;
}
void operator delete(void* pointer) noexcept { std::free(pointer); }
void operator delete(void* pointer, std::size_t) noexcept { std::free(pointer); }

namespace mrac::ident {
namespace {

void* volatile g_sink = nullptr;  // keeps the compiler from eliding the probe

TEST(CommissionerAllocation, TheCounterSeesNew) {
  g_allocations = 0;
  g_counting = true;
  g_sink = ::operator new(64);
  g_counting = false;
  ::operator delete(g_sink);
  EXPECT_EQ(g_allocations.load(), 1);
}

TEST(CommissionerAllocation, AWholeExcitationAllocatesNothing) {
  JointCommissioningParams params;
  params.excitation.start_s = 0.5;
  params.excitation.duration_s = 20.0;
  auto commissioner = JointCommissioner::create(3, params);
  ASSERT_TRUE(commissioner.has_value());
  const std::array<double, 3> others{0.1, -0.2, 0.3};
  double position_deg = 0.0;
  double velocity_deg_s = 0.0;
  g_allocations = 0;
  g_counting = true;
  for (int n = 0; n < 2200; ++n) {  // the whole window and past its end (the record is full)
    const ExcitationOutput out = commissioner->step(n * 0.01, position_deg, others);
    velocity_deg_s += 0.01 * (-40.0 * velocity_deg_s + 3000.0 * out.voltage_v);
    position_deg += 0.01 * velocity_deg_s;
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_EQ(commissioner->recorded(), 2000U);
}

}  // namespace
}  // namespace mrac::ident
