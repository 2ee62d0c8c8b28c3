#include "mrac/service/guarded_main.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace mrac::service {
namespace {

int returns_three(int, char**) { return 3; }
int throws_runtime_error(int, char**) { throw std::runtime_error("yaml-cpp: bad conversion"); }
int throws_an_int(int, char**) { throw 42; }

int guarded(int (*body)(int, char**), std::string& err) {
  char name[] = "test";
  char* argv[] = {name, nullptr};
  testing::internal::CaptureStderr();
  const int code = guarded_main("mrac-test", 1, argv, body);
  err = testing::internal::GetCapturedStderr();
  return code;
}

TEST(GuardedMain, ReturnsTheBodysExitCode) {
  std::string err;
  EXPECT_EQ(guarded(returns_three, err), 3);
  EXPECT_EQ(err, "");
}

TEST(GuardedMain, StdExceptionIsOneMessageNamingTheProgramAndExitOne) {
  std::string err;
  EXPECT_EQ(guarded(throws_runtime_error, err), 1);
  EXPECT_EQ(err, "mrac-test: fatal: uncaught exception: yaml-cpp: bad conversion\n");
}

TEST(GuardedMain, AnyOtherExceptionIsCaughtToo) {
  std::string err;
  EXPECT_EQ(guarded(throws_an_int, err), 1);
  EXPECT_EQ(err, "mrac-test: fatal: uncaught exception of unknown type\n");
}

}  // namespace
}  // namespace mrac::service
