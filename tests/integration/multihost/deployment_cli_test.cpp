// mrac-launch with a deployment file, no namespaces needed: the plan without --host, the clear
// errors of a bad --host or file, and the profiles --host writes.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "process.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;

const std::string kFile = std::string(MRAC_SOURCE_DIR) + "/deploy/launch/multihost.yaml";

RunResult launch(const std::vector<std::string>& args, const std::string& dir) {
  std::vector<std::string> argv = {bin_path("mrac-launch")};
  argv.insert(argv.end(), args.begin(), args.end());
  return run(argv, 30s, dir + "/launch.log");
}

TEST(DeploymentCli, WithoutHostItPrintsWhatToRunWhereAndStartsNothing) {
  const std::string dir = scratch_dir("deployment_cli_plan");
  const auto r = launch({kFile, "--domain", "7", "--out", dir + "/out"}, dir);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("is a deployment over 3 hosts"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("on io (10.77.14.1): arm_sim, gateway, supervisor"), std::string::npos);
  EXPECT_NE(r.output.find("on joints34 (10.77.14.3): joint3, joint4, planner, recorder"),
            std::string::npos);
  EXPECT_NE(r.output.find("--domain 7 --out " + dir + "/out --host joints12"), std::string::npos)
      << "the command to run there, with the user's own arguments";
  EXPECT_FALSE(std::filesystem::exists(dir + "/out/logs")) << "nothing started";
}

TEST(DeploymentCli, AnUnknownHostOrHostOnASingleHostFileIsAClearError) {
  const std::string dir = scratch_dir("deployment_cli_errors");
  auto r = launch({kFile, "--host", "nowhere", "--out", dir + "/out"}, dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--host 'nowhere' is not a host of " + kFile +
                          " (its hosts: io, joints12, joints34)"),
            std::string::npos)
      << r.output;
  r = launch({std::string(MRAC_SOURCE_DIR) + "/deploy/launch/sim.yaml", "--host", "io", "--out",
              dir + "/out"},
             dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("has no hosts list"), std::string::npos) << r.output;
  const std::string bad = dir + "/bad.yaml";
  std::string text = read_file(kFile);
  text.replace(text.find("processes: [joint1, joint2]"), 27, "processes: [joint1, joint9]");
  std::ofstream(bad) << text;
  r = launch({bad, "--out", dir + "/out"}, dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("'joint9' is not a process of the file"), std::string::npos) << r.output;
  // A deployment file's profiles are generated per process: a dds_profile variable is refused.
  const std::string with_profile = dir + "/with_profile.yaml";
  text = read_file(kFile);
  text.replace(text.find("defaults:"), 9, "defaults:\n  dds_profile: deploy/dds/interop.xml");
  std::ofstream(with_profile) << text;
  r = launch({with_profile, "--host", "io", "--out", dir + "/out"}, dir);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("dds_profile: a deployment file's profiles are generated"),
            std::string::npos)
      << r.output;
}

TEST(DeploymentCli, ProfilesOnlyWritesOneProfilePerProcessOfTheHost) {
  const std::string dir = scratch_dir("deployment_cli_profiles");
  const auto r = launch({kFile, "--host", "joints12", "--profiles-only", "--out", dir}, dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* process : {"joint1", "joint2"}) {
    const std::string xml = read_file(dir + "/dds/" + std::string(process) + ".xml");
    EXPECT_NE(xml.find("process '" + std::string(process) + "' on host 'joints12'"),
              std::string::npos);
    EXPECT_NE(xml.find("<interfaceWhiteList><address>10.77.14.2</address>"), std::string::npos);
    EXPECT_NE(xml.find("<address>10.77.14.3</address>"), std::string::npos) << "peer joints34";
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/dds/gateway.xml")) << "another host's process";
}

}  // namespace
}  // namespace mrac::test
