#include "mrac/service/run_main.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace mrac::service {
namespace {

// The skeleton as a tool sees it: its options, start(), its work; stderr captured.
struct Ran {
  int code = -1;
  std::string err;
};

Ran run_tool(std::vector<std::string> args, MainBody body) {
  args.insert(args.begin(), "mrac-test");
  std::vector<char*> argv;
  for (auto& a : args) {
    argv.push_back(a.data());
  }
  argv.push_back(nullptr);
  testing::internal::CaptureStderr();
  testing::internal::CaptureStdout();
  const int code = run_main({.program = "mrac-test",
                             .about = "mrac-test: the skeleton under test",
                             .common_options = false,
                             .logging = Logging::kNone,
                             .report = Report::kStderr},
                            static_cast<int>(args.size()), argv.data(), body);
  testing::internal::GetCapturedStdout();
  return {code, testing::internal::GetCapturedStderr()};
}

Outcome with_a_robot_option(Main& main) {
  std::string robot;
  main.app.add_option("--robot", robot, "Robot YAML");
  if (const auto code = main.start()) {
    return *code;
  }
  if (robot == "refused") {
    return bad_input(Error{"refused: arm: not a map"});
  }
  if (robot == "bus") {
    return failure("bring-up failed: no heartbeat from node 3");
  }
  if (robot == "throw") {
    throw std::runtime_error("yaml-cpp: bad conversion");
  }
  return kExitTimeout;  // a code of the body's own passes through
}

TEST(RunMain, BadInputIsTwoAndOneLineNamingTheProgram) {
  const Ran r = run_tool({"--robot", "refused"}, with_a_robot_option);
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_EQ(r.err, "mrac-test: refused: arm: not a map\n");
}

TEST(RunMain, FailureIsOne) {
  const Ran r = run_tool({"--robot", "bus"}, with_a_robot_option);
  EXPECT_EQ(r.code, kExitFailure);
  EXPECT_EQ(r.err, "mrac-test: bring-up failed: no heartbeat from node 3\n");
}

TEST(RunMain, AnExceptionIsOneMessageAndExitOne) {
  const Ran r = run_tool({"--robot", "throw"}, with_a_robot_option);
  EXPECT_EQ(r.code, kExitFailure);
  EXPECT_EQ(r.err, "mrac-test: fatal: uncaught exception: yaml-cpp: bad conversion\n");
}

TEST(RunMain, TheBodysCodePassesThrough) {
  EXPECT_EQ(run_tool({"--robot", "fine"}, with_a_robot_option).code, kExitTimeout);
}

TEST(RunMain, AnUnknownOptionIsTwoNamingTheProgramAndTheOption) {
  const Ran r = run_tool({"--no-such-option"}, with_a_robot_option);
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find("mrac-test: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--no-such-option"), std::string::npos) << r.err;
}

TEST(RunMain, HelpIsZero) { EXPECT_EQ(run_tool({"--help"}, with_a_robot_option).code, kExitOk); }

}  // namespace
}  // namespace mrac::service
