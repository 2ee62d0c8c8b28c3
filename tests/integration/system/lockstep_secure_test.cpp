// The lock-step paper run secured (docs/security.md): the PKI-DH handshakes take seconds, and
// the run must still give the in-process experiment's RMS (issue 15). Before, the recorder
// matched late, its first cycle (~1116) was taken as the start, and joint 4 read 1.27
// instead of 3.01 deg.
#include <gtest/gtest.h>

#include "lockstep_rms.hpp"
#include "security_pki.hpp"
#include "system_run.hpp"

namespace mrac::test {
namespace {

TEST(LockStepSecure, SecuredRunAgreesWithTheInProcessExperimentWithinOnePercent) {
  const std::string pki = security_pki();
  auto args = lockstep_paper_args();
  args.insert(args.end(), {"--secure", pki});
  SystemRun system({"lockstep_secure", args, 6});
  expect_lockstep_rms_matches(system, scratch_dir("lockstep_secure_experiment"));
}

}  // namespace
}  // namespace mrac::test
