// mrac-commission live against the simulated system (deploy/launch/commission.yaml): it runs as
// the four mrac-joint participants through the gateway and the simulated CiA 402 drives, with
// the supervisor RUNNING and the planner holding.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <thread>

#include "mrac/config/control_config.hpp"
#include "process.hpp"

namespace mrac::test {
namespace {

using std::chrono::seconds;

class LiveCommissioning {
 public:
  LiveCommissioning(const std::string& name, unsigned salt, std::vector<std::string> extra)
      : out_(scratch_dir(name)), domain_(test_domain_id(salt * 13 + 5)), launcher_([&] {
          const unsigned port =
              40000U + (static_cast<unsigned>(getpid()) * 37U + salt * 2U) % 20000U;
          extra.insert(extra.end(), {"--timeout", "120"});
          return ChildProcess::start(
              launch_argv(std::string(MRAC_SOURCE_DIR) + "/deploy/launch/commission.yaml", domain_,
                          out_, port, "deploy/robots/arm4.yaml", extra),
              out_ + "/launch_stdout.log");
        }()) {}

  std::optional<int> wait(seconds timeout) { return launcher_.wait_for(timeout); }
  std::string commission_log() const { return read_file(out_ + "/logs/commission.log"); }
  const std::string& out() const { return out_; }
  unsigned domain() const { return domain_; }

  /// Waits until the commission log contains `text`.
  bool wait_for_log(const std::string& text, seconds timeout) const {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      if (commission_log().find(text) != std::string::npos) {
        return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return false;
  }

 private:
  std::string out_;
  unsigned domain_;
  ChildProcess launcher_;
};

// 10 s per joint: at 4 s the compliant joint 1 is refused as not reproducible for 3 of 8
// excitation seeds in process, and the live run's noise differs from run to run (the arm
// simulator free-runs 39-41 periods before the first SYNC), so the test flaked; at 10 s all 8
// seeds fit in process (docs/commissioning.md).
TEST(CommissionLiveTest, CommissionsEveryJointAndWritesALoadableControlYaml) {
  LiveCommissioning run("commission_live_ok", 1, {"--set", "excitation_s=10"});
  const auto code = run.wait(seconds(100));
  ASSERT_TRUE(code.has_value()) << "mrac-launch did not end in 100 s";
  EXPECT_EQ(*code, 0) << run.commission_log();
  const std::string log = run.commission_log();
  EXPECT_NE(log.find("supervisor RUNNING, every drive enabled"), std::string::npos) << log;
  std::printf("%s\n", log.c_str());

  const std::string json = read_file(run.out() + "/commissioned.json");
  for (const char* id : {"\"id\": 1", "\"id\": 2", "\"id\": 3", "\"id\": 4"}) {
    EXPECT_NE(json.find(id), std::string::npos) << json;
  }
  auto config = config::load_control_config_file(run.out() + "/commissioned.yaml");
  ASSERT_TRUE(config.has_value()) << config.error().message;
  ASSERT_EQ(config->joints.size(), 4U);
  for (const control::LawParams& joint : config->joints) {
    EXPECT_GT(joint.mrac_dr.mrac.nominal.gain_deg_s2_per_v, 0.0);
    EXPECT_GT(joint.mrac_dr.mrac.nominal.damping_per_s, 0.0);
  }
}

TEST(CommissionLiveTest, AbortsWithZeroCommandWhenABoundWouldBeCrossed) {
  LiveCommissioning run("commission_live_bound", 2, {"--set", "window_deg=0.3"});
  const auto code = run.wait(seconds(60));
  ASSERT_TRUE(code.has_value()) << "mrac-launch did not end in 60 s";
  EXPECT_EQ(*code, 1);
  const std::string log = run.commission_log();
  EXPECT_NE(log.find("would be crossed"), std::string::npos) << log;
  EXPECT_NE(log.find("left at 0 V"), std::string::npos) << log;
  EXPECT_EQ(read_file(run.out() + "/commissioned.yaml"), "");
}

TEST(CommissionLiveTest, AbortsWhenTheSupervisorLeavesRunning) {
  LiveCommissioning run("commission_live_stop", 3, {"--set", "excitation_s=30"});
  ASSERT_TRUE(run.wait_for_log("excitation starts", seconds(40))) << run.commission_log();
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const RunResult stop = run_tool("mrac-move", {"--stop"}, run.domain(), run.out(), seconds(20));
  EXPECT_EQ(stop.exit_code, 0) << stop.output;
  const auto code = run.wait(seconds(30));
  ASSERT_TRUE(code.has_value()) << "mrac-launch did not end in 30 s after the stop";
  EXPECT_EQ(*code, 1);
  const std::string log = run.commission_log();
  EXPECT_NE(log.find("the supervisor left RUNNING"), std::string::npos) << log;
  EXPECT_NE(log.find("left at 0 V"), std::string::npos) << log;
}

}  // namespace
}  // namespace mrac::test
