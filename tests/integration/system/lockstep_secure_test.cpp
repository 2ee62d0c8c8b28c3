// The lock-step paper run secured (docs/security.md): the PKI-DH handshakes take seconds, and
// the run must still give the in-process experiment's RMS. Before, the recorder matched late,
// its first cycle (~1116) was taken as the start, and joint 4 read 1.27 instead of 3.01 deg.
// With the gateway's --lockstep-observer it gave the in-process RMS to six digits in the runs
// that completed.
//
// Its start-up failed about 1 run in 3 here before (2026-12-17), in two ways, both fixed at
// their cause: a controller that matched the planner after its one write of setpoint 1 never
// answered cycle 1 (now the planner writes a cycle's setpoints again when the gateway re-sends
// its JointState, docs/topics.md "Cycle pairing"); and the drives' heartbeat consumers timed
// out (EMCY 0x8130, FAULT) while the gateway waited seconds for the secured matches (now the
// master heartbeat goes on in that wait, docs/can-protocol.md). A third showed once re-enabled:
// the recorder matched joint 2's controller at cycle 1083 and mrac-report left out the cycles
// before (now the controllers' and the planner's first samples wait for mrac-record too).
// Like the unsecured lock-step runs it still fails when one cycle stalls past 100 ms of wall
// clock (a starved process: the supervisor's silence bound, the simulator's SYNC timeout),
// measured at loads of 7-13 on this 2-core machine (docs/security.md).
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
