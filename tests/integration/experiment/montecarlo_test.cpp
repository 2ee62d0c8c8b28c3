// mrac-experiment --scenario montecarlo with 4 plants: it exits 0, prints the targets, and its
// JSON has the documented shape (docs/experiment.md) with finite statistics; a bad --plants is a usage error.
#include <gtest/gtest.h>

#include <chrono>
#include <string>

#include "process.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;

TEST(MonteCarlo, FourPlantsGiveTheIssuesJsonWithFiniteStatistics) {
  const std::string dir = scratch_dir("montecarlo_four");
  const std::string json = dir + "/mc.json";

  const RunResult result =
      run({bin_path("mrac-experiment"), "--scenario", "montecarlo", "--plants", "4", "--seed",
           "7", "--threads", "2", "--out", dir, "--json", json, "--no-figures"},
          150s, dir + "/mrac-experiment.log");
  const RunResult check =
      run({"/usr/bin/python3", MRAC_CHECKER, json, "4", "7"}, 30s, dir + "/check.log");

  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("Targets (docs/experiment.md):"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("diverged mrac_dr runs:"), std::string::npos);
  EXPECT_EQ(check.exit_code, 0) << check.output;
}

TEST(MonteCarlo, ZeroPlantsIsAUsageError) {
  const std::string dir = scratch_dir("montecarlo_zero");

  const RunResult result = run({bin_path("mrac-experiment"), "--scenario", "montecarlo",
                                "--plants", "0", "--out", dir, "--no-figures"},
                               30s, dir + "/mrac-experiment.log");

  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("--plants"), std::string::npos) << result.output;
}

}  // namespace
}  // namespace mrac::test
