// The shipped 3-host deployment secured (docs/security.md, docs/deployment.md): every process
// on its namespace host proves its role with a make-pki identity, the RTPS messages are signed,
// and the lock-step paper run still equals the in-process experiment.
//
// Its one run before (2026-12-17, load ~5) ended at lock-step cycle 2292: the supervisor saw
// joint 1's controller silent (FAULT) and the gateway then timed out waiting for commands. The
// lock-step protocol could not recover a lost sample then: the gateway re-sent JointState k
// after 100 ms, but a controller that had answered k rejected it as a duplicate and never sent
// its command again, and 100 ms is also the supervisor's silence bound. Now the gateway
// re-sends after 20 ms and the controller answers a re-sent JointState with the same command
// again (docs/topics.md "Cycle pairing"). That run's logs are gone, so the lost command is
// inferred from the two symptoms, not seen.
// Like the unsecured lock-step runs it still fails when one cycle stalls past 100 ms of wall
// clock (a starved process: the supervisor's silence bound, the simulator's SYNC timeout),
// measured at loads of 7-13 on this 2-core machine (docs/security.md).
#include <gtest/gtest.h>

#include <cstdio>

#include "lab_test.hpp"
#include "lockstep_rms.hpp"
#include "multihost_run.hpp"
#include "security_pki.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;
using SecureMultihost = LabTest;

TEST_F(SecureMultihost, SignedLockStepPaperRunAcrossThreeHostsEqualsTheInProcessRun) {
  std::string why;
  auto lab = NetnsLab::create(3, why);
  if (!lab) {
    GTEST_SKIP() << why;
  }
  const std::string pki = security_pki();
  const auto in_process = in_process_rms(scratch_dir("multihost_secure_experiment"));
  ASSERT_EQ(in_process.size(), 4U);
  const std::vector<std::string> args = {
      "--lockstep", "--law",    "mrac", "--trajectory", "sine:T=20",  "--duration", "40",
      "--timeout",  "200",      "--secure", pki,       "--protection", "SIGN"};
  MultihostRun multi(*lab, {"multihost_secure", "deploy/launch/multihost.yaml", args, 43});
  const auto code = multi.launcher("joints34").wait_for(230s);  // the planner ends the run
  ASSERT_TRUE(code.has_value()) << multi.logs();
  ASSERT_EQ(*code, 0) << multi.logs();
  multi.stop_all();
  const auto report = run({bin_path("mrac-report"), multi.out("joints34"), "--law", "mrac",
                           "--duration", "40", "--json", multi.out() + "/report.json"},
                          60s, multi.out() + "/report.log");
  ASSERT_EQ(report.exit_code, 0) << report.output;
  const auto measured = rms_after(read_file(multi.out() + "/report.json"), 0);
  ASSERT_EQ(measured.size(), 4U);
  for (std::size_t j = 0; j < 4; ++j) {
    std::printf("MULTIHOST secured lockstep joint %zu RMS: 3 hosts %.6f deg, in-process %.6f deg\n",
                j + 1, measured[j], in_process[j]);
    EXPECT_NEAR(measured[j], in_process[j], 0.001 * in_process[j]) << "joint " << j + 1;
  }
}

}  // namespace
}  // namespace mrac::test
