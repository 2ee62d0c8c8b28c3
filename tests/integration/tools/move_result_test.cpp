// mrac-move against the whole system: it waits for the planner's MotionResult and exits 1 on a
// rejection with the planner's reason, 0 once a good goal is done; every request and result is
// recorded; and a normal run, which the planner ends, logs no error in any process.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "system_run.hpp"
#include "tools_support.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;

TEST(MoveResult, RejectionsExit1WithTheReasonAndAGoodGoalExits0WhenDone) {
  SystemRun run(
      {"tools_move_result", {"--law", "mrac_dr", "--trajectory", "hold", "--duration", "120"}, 7});
  ASSERT_TRUE(run.wait_for_safety("RUNNING", 40s)) << run.launch_log();
  std::this_thread::sleep_for(1s);

  const auto outside = run.tool("mrac-move", {"--goal", "200,0,0,0"}, 30s);
  EXPECT_EQ(outside.exit_code, 1) << outside.output;
  EXPECT_TRUE(contains(outside.output, "point-to-point goal 200, 0, 0, 0 deg")) << outside.output;
  EXPECT_TRUE(contains(outside.output,
                       "rejected by the planner: joint 1: goal outside the joint "
                       "limits: 200 deg"))
      << outside.output;

  const auto good = run.tool("mrac-move", {"--goal", "10,-5,5,10", "--speed", "0.5"}, 30s);
  EXPECT_EQ(good.exit_code, 0) << good.output;
  EXPECT_TRUE(contains(good.output, "accepted by the planner (planned motion")) << good.output;
  EXPECT_TRUE(contains(good.output, "goal 10, -5, 5, 10 deg, velocity scale 0.5 done"))
      << good.output;

  const auto stop = run.tool("mrac-move", {"--stop"}, 30s);
  EXPECT_EQ(stop.exit_code, 0) << stop.output;
  ASSERT_TRUE(run.wait_for_safety("STOPPED", 20s)) << run.launch_log();
  const auto stopped = run.tool("mrac-move", {"--goal", "1,0,0,0"}, 30s);
  EXPECT_EQ(stopped.exit_code, 1) << stopped.output;
  EXPECT_TRUE(contains(stopped.output,
                       "rejected by the planner: the planner is not running "
                       "(supervisor state STOPPED"))
      << stopped.output;

  const auto unwaited = run.tool("mrac-move", {"--goal", "1,0,0,0", "--no-wait"}, 30s);
  EXPECT_EQ(unwaited.exit_code, 0) << unwaited.output;
  EXPECT_TRUE(contains(unwaited.output, "acknowledged")) << unwaited.output;
  // More rejections, each from its own short-lived mrac-move: every one must be recorded.
  constexpr int kMoreRejections = 6;
  for (int i = 0; i < kMoreRejections; ++i) {
    const auto more = run.tool("mrac-move", {"--goal", i % 2 == 0 ? "200,0,0,0" : "2,0,0,0"}, 30s);
    EXPECT_EQ(more.exit_code, 1) << more.output;
  }

  std::this_thread::sleep_for(1s);
  run.launcher().signal(SIGTERM);
  ASSERT_TRUE(run.launcher().wait_for(30s).has_value());

  // Every request recorded, each with its results: rejected; accepted + done; rejected (STOPPED);
  // rejected (--no-wait); 6 x rejected. The planner's end of run (status 4, request id 0) only
  // when the recorder outlives it: here both get SIGTERM together.
  const auto requests = read_csv(run.out() + "/recording/MotionRequest.csv");
  EXPECT_EQ(requests.size(), 4U + kMoreRejections) << "MotionRequest rows recorded";
  std::map<double, std::vector<int>> results;  // request id -> statuses, in order
  int ended = 0;
  for (const auto& row : read_csv(run.out() + "/recording/MotionResult.csv")) {
    const int status = static_cast<int>(row.at("status"));
    if (status == 4) {
      ++ended;
    } else {
      results[row.at("request_id")].push_back(status);
    }
  }
  int rejected = 0, done = 0;
  for (const auto& request : requests) {
    const auto& statuses = results[request.at("request_id")];
    if (statuses == std::vector<int>{1}) {
      ++rejected;
    } else {
      EXPECT_EQ(statuses, (std::vector<int>{0, 2})) << "request " << request.at("request_id");
      ++done;
    }
  }
  EXPECT_EQ(rejected, 3 + kMoreRejections);
  EXPECT_EQ(done, 1);
  EXPECT_EQ(results.size(), requests.size()) << "a result whose request was not recorded";
  EXPECT_LE(ended, 1);
}

TEST(MoveResult, ANormalRunThatThePlannerEndsLogsNoErrorInAnyProcess) {
  SystemRun run({"tools_normal_end", {"--duration", "5"}, 8});
  const auto code = run.launcher().wait_for(120s);
  ASSERT_TRUE(code.has_value()) << run.launch_log();
  EXPECT_EQ(*code, 0) << run.launch_log();

  static const std::regex kBad(R"(\] (error|critical) )");
  int logs = 0;
  for (const auto& entry : std::filesystem::directory_iterator(run.out() + "/logs")) {
    ++logs;
    const std::string text = read_file(entry.path().string());
    std::smatch match;
    EXPECT_FALSE(std::regex_search(text, match, kBad))
        << entry.path().filename() << ":\n"
        << text.substr(static_cast<std::size_t>(std::max<long>(0, match.position() - 200)), 600);
  }
  EXPECT_GE(logs, 9);
  const std::string supervisor = read_file(run.out() + "/logs/supervisor.log");
  EXPECT_TRUE(contains(supervisor, "the planner announced the end of its run")) << supervisor;
}

}  // namespace
}  // namespace mrac::test
