// How long the arm simulator waits for SYNC (services/arm_sim/sync_timeout.hpp): 100 ms in real
// time and before the first SYNC; in lock-step the backstop while the master is heard, 100 ms
// again once a drive's heartbeat consumer timed out.
#include "sync_timeout.hpp"

#include <gtest/gtest.h>

namespace mrac::arm_sim {
namespace {

constexpr std::int64_t kMs = 1'000'000;

constexpr SyncTimeoutConfig kRealTime{100 * kMs, false, 2000 * kMs};
constexpr SyncTimeoutConfig kLockStep{100 * kMs, true, 2000 * kMs};

TEST(SyncTimeout, RealTimeWaitsTheSyncTimeoutWhateverTheMaster) {
  EXPECT_EQ(sync_quiet_allowed_ns(kRealTime, true, false), 100 * kMs);
  EXPECT_EQ(sync_quiet_allowed_ns(kRealTime, true, true), 100 * kMs);
  EXPECT_EQ(sync_quiet_allowed_ns(kRealTime, false, false), 100 * kMs);
}

TEST(SyncTimeout, LockStepWaitsTheBackstopWhileTheMasterIsHeard) {
  // A 131 ms cycle (measured at load ~12) no longer lets the physics free-run.
  EXPECT_EQ(sync_quiet_allowed_ns(kLockStep, true, false), 2000 * kMs);
  EXPECT_GT(sync_quiet_allowed_ns(kLockStep, true, false), 131 * kMs);
}

TEST(SyncTimeout, LockStepWithTheMasterLostWaitsTheSyncTimeout) {
  EXPECT_EQ(sync_quiet_allowed_ns(kLockStep, true, true), 100 * kMs);
}

TEST(SyncTimeout, LockStepBeforeTheFirstSyncWaitsTheSyncTimeout) {
  EXPECT_EQ(sync_quiet_allowed_ns(kLockStep, false, false), 100 * kMs);
}

}  // namespace
}  // namespace mrac::arm_sim
