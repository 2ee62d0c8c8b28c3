// sleep_until_stop_or(): a pending SIGINT/SIGTERM (blocked by block_stop_signals()) ends the
// sleep at once and becomes a stop request; without one it returns at its deadline. Its own
// executable: the stop request it makes cannot be taken back.
#include "mrac/service/stop_wait.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>

#include "mrac/service/signals.hpp"

namespace mrac::service {
namespace {

using std::chrono::steady_clock;

TEST(StopWait, APendingSigtermEndsTheSleepAtOnceAndRequestsTheStop) {
  install_stop_handlers();
  block_stop_signals();
  const auto past = steady_clock::now() - std::chrono::seconds(1);
  sleep_until_stop_or(past);  // nothing pending, deadline gone: returns
  ASSERT_FALSE(stop_requested());

  ASSERT_EQ(raise(SIGTERM), 0);  // blocked: pending, the handler has not run
  EXPECT_FALSE(stop_requested());
  const auto start = steady_clock::now();
  sleep_until_stop_or(start + std::chrono::hours(1));

  EXPECT_TRUE(stop_requested());
  EXPECT_LT(steady_clock::now() - start, std::chrono::seconds(10));
}

}  // namespace
}  // namespace mrac::service
