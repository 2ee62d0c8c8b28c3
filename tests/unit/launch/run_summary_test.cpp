#include "mrac/launch/run_summary.hpp"

#include <gtest/gtest.h>

namespace mrac::launch {
namespace {

TEST(JsonString, EscapesQuotesBackslashesAndControls) {
  EXPECT_EQ(json_string("a\"b\\c\nd\x01"), "\"a\\\"b\\\\c\\nd\\u0001\"");
}

TEST(RunSummary, ListsPidsRestartsExitCodesAndFailures) {
  RunSummary summary;
  summary.launch_file = "sim.yaml";
  summary.end_reason = "signal SIGTERM";
  summary.exit_code = 1;
  ProcessRun joint;
  joint.name = "joint2";
  joint.exec = "/bin/mrac-joint";
  joint.args = {"--joint", "2"};
  joint.pids = {100, 200};
  joint.restarts = 1;
  joint.exits = {ProcessExit{100, -1, 9, false}, ProcessExit{200, 0, 0, true}};
  joint.failure = "killed by signal 9 (SIGKILL)";
  summary.processes.push_back(joint);

  const std::string json = to_json(summary);

  EXPECT_NE(json.find("\"failed\": [\"joint2\"]"), std::string::npos) << json;
  EXPECT_NE(json.find("\"pids\": [100, 200]"), std::string::npos) << json;
  EXPECT_NE(json.find("\"exit_codes\": [137, 0]"), std::string::npos) << json;
  EXPECT_NE(json.find("\"restarts\": 1"), std::string::npos) << json;
  EXPECT_NE(json.find("{\"pid\": 100, \"exit_code\": null, \"signal\": 9, \"during_stop\": false}"),
            std::string::npos)
      << json;
  EXPECT_NE(json.find("\"args\": [\"--joint\", \"2\"]"), std::string::npos) << json;
}

}  // namespace
}  // namespace mrac::launch
