// Zero allocations in step(): a replaced global operator new and a linker-wrapped malloc
// count every allocation made while `g_counting` is set.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "law_params.hpp"
#include "lti_plant.hpp"
#include "mrac/control/joint_law.hpp"

extern "C" {
void* __real_malloc(std::size_t size);
void* __real_calloc(std::size_t count, std::size_t size);
void* __real_realloc(void* pointer, std::size_t size);
}

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};

void note_allocation() {
  if (g_counting.load(std::memory_order_relaxed)) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
  }
}

void* allocate(std::size_t size) {
  note_allocation();
  void* pointer = __real_malloc(size == 0 ? 1 : size);
  if (pointer == nullptr) {
    throw std::bad_alloc();
  }
  return pointer;
}

// Counts the allocations made by `body`.
template <class Body>
long allocations_in(Body&& body) {
  g_allocations = 0;
  g_counting = true;
  body();
  g_counting = false;
  return g_allocations.load();
}
}  // namespace

extern "C" {
void* __wrap_malloc(std::size_t size) {
  note_allocation();
  return __real_malloc(size);
}
void* __wrap_calloc(std::size_t count, std::size_t size) {
  note_allocation();
  return __real_calloc(count, size);
}
void* __wrap_realloc(void* pointer, std::size_t size) {
  note_allocation();
  return __real_realloc(pointer, size);
}
}

void* operator new(std::size_t size) { return allocate(size); }
void* operator new[](std::size_t size) { return allocate(size); }
void operator delete(void* pointer) noexcept { std::free(pointer); }
void operator delete[](void* pointer) noexcept { std::free(pointer); }
void operator delete(void* pointer, std::size_t) noexcept { std::free(pointer); }
void operator delete[](void* pointer, std::size_t) noexcept { std::free(pointer); }

namespace mrac::control {
namespace {

void* volatile g_sink = nullptr;  // keeps the compiler from eliding the probes below

TEST(AllocationCounter, SeesNewAndMalloc) {
  EXPECT_EQ(allocations_in([] {
              g_sink = ::operator new(64);
              ::operator delete(g_sink);
            }),
            1);
  EXPECT_EQ(allocations_in([] {
              g_sink = std::malloc(32);
              std::free(g_sink);
            }),
            1);
}

// mrac_dr with every robust modification on (docs/mrac_dr.md).
LawParams robust_params() {
  LawParams p = testing::joint2_params();
  p.mrac_dr.mrac.adaptation.e_modification = 0.5;
  p.mrac_dr.mrac.adaptation.gradient_normalisation = 1e-3;
  p.mrac_dr.dead_zone_sigmas = 3.0;
  p.mrac_dr.confidence = {.gain_stderr_deg_s2_per_v = 200.0, .damping_stderr_per_s = 2.0};
  p.mrac_dr.confidence_box.sigmas = 4.0;
  p.mrac_dr.observer_backoff_limit_v = 0.05;
  return p;
}

TEST(Allocation, StepResetDiagnosticsStateRestoreAndAppliedVoltageAllocateNothing) {
  for (int variant = 0; variant < 5; ++variant) {
    const LawId id = variant < 4 ? testing::kAllLaws[variant] : LawId::kMracDr;
    auto law =
        JointLaw::create(id, variant < 4 ? testing::joint2_params() : robust_params(), 0.01);
    ASSERT_TRUE(law.has_value()) << law.error().message;
    testing::LtiPlant plant(5015.0, 30.6, 0.01, 0.0035);
    const testing::SineSum trajectory{{{30.0, 0.1}}};
    std::vector<SetpointDeg> setpoints;
    for (int k = 0; k < 1000; ++k) {
      setpoints.push_back(trajectory.at(k * 0.01));
    }

    const long allocations = allocations_in([&] {
      for (int k = 0; k < 1000; ++k) {
        const LawOutput out =
            law->step(plant.measure(), setpoints[static_cast<std::size_t>(k)], 0.01);
        plant.advance(out.voltage_v, 200.0);
        if (k >= 800 && k < 900) {
          law->use_applied_voltage(out.voltage_v);  // the silent controller's path
        }
        if (k == 500) {
          law->reset();
        }
        if (k == 700) {
          if (const auto adapted = law->adapted_state()) {
            static_cast<void>(law->restore(*adapted));  // the warm-start path
          }
        }
      }
      static_cast<void>(law->diagnostics());
    });

    EXPECT_EQ(allocations, 0) << law_name(id) << (variant == 4 ? " (robust)" : "");
  }
}

}  // namespace
}  // namespace mrac::control
