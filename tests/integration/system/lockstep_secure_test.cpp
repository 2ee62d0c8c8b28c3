// The lock-step paper run secured (docs/security.md): the PKI-DH handshakes take seconds, and
// the run must still give the in-process experiment's RMS. Before, the recorder matched late,
// its first cycle (~1116) was taken as the start, and joint 4 read 1.27 instead of 3.01 deg.
//
// The gateway starts 3 s after the others here. An open defect otherwise makes this case
// flaky: a controller whose JointSetpoint reader matches the planner only after the planner's
// one write of setpoint 1 never answers cycle 1 (lock-step waits for that exact setpoint), and
// the gateway's wait before cycle 1 does not cover planner -> controller matching. Seen once in
// about six secured runs on a loaded machine ("no command for cycle 1 from joint(s) 2, 3").
#include <gtest/gtest.h>

#include "lockstep_rms.hpp"
#include "security_pki.hpp"
#include "system_run.hpp"

namespace mrac::test {
namespace {

TEST(LockStepSecure, SecuredRunAgreesWithTheInProcessExperimentWithinOnePercent) {
  const std::string pki = security_pki();
  const std::string dir = scratch_dir("lockstep_secure_files");
  const std::string path = sim_yaml_with_late("mrac-gateway", 3, dir + "/sim_late_gateway.yaml");
  ASSERT_FALSE(path.empty()) << "sim.yaml's gateway entry changed";

  auto args = lockstep_paper_args();
  args.insert(args.end(), {"--secure", pki});
  SystemOptions options{"lockstep_secure", args, 6};
  options.launch_file = path;
  SystemRun system(options);
  expect_lockstep_rms_matches(system, scratch_dir("lockstep_secure_experiment"));
}

}  // namespace
}  // namespace mrac::test
