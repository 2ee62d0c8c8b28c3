// A bad bus (docs/safety.md), injected by mrac-arm-sim options: dropped TPDOs (1 %, 10 %), drives that
// fall silent, an EMCY, and corrupted, wrong-DLC, unknown-id and duplicated frames. A gap of up
// to 3 cycles is held and counted, a longer one stops the arm (bus fault), an EMCY faults it,
// and nothing crashes or hangs.
#include <gtest/gtest.h>

#include <regex>
#include <sstream>
#include <thread>

#include "fault_run.hpp"
#include "mrac/common/clock.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;

FaultRunOptions bus_case(const std::string& name, unsigned salt,
                         std::vector<std::string> arm_sim_args) {
  FaultRunOptions o(name, {"--law", "mrac", "--duration", "60", "--rate", "100"}, salt);
  o.arm_sim_args = std::move(arm_sim_args);
  return o;
}

// Longest run of consecutive held (flag bit 0) JointState samples of one joint.
int longest_held_run(const std::vector<Row>& joint_states) {
  int run = 0;
  int longest = 0;
  for (const auto& r : joint_states) {
    run = (static_cast<int>(r.at("flags")) & 1) != 0 ? run + 1 : 0;
    longest = std::max(longest, run);
  }
  return longest;
}

double total(const Row& gateway_status, const std::string& field) {
  double sum = 0;
  for (int d = 0; d < 4; ++d) {
    sum += gateway_status.at("drives_" + std::to_string(d) + "_" + field);
  }
  return sum;
}

void dropped_tpdos(const std::string& percent, unsigned salt) {
  const std::string name = "fault_bus_drop_" + percent + "pct";
  FaultRun run(bus_case(name, salt, {"--drop-tpdo-percent", percent, "--fault-seed", "7"}));
  ASSERT_TRUE(run.wait_for_state(2, 60s));
  const auto start_ns = static_cast<double>(realtime_ns());
  std::this_thread::sleep_for(8s);
  ASSERT_TRUE(run.finish().has_value());

  const auto gw = run.rows("GatewayStatus");
  ASSERT_FALSE(gw.empty());
  const double gaps = total(gw.back(), "tpdo_gaps");
  report(name, "tpdo_gaps_counted", gaps, "count");
  EXPECT_GT(gaps, 0.0) << "dropped TPDOs were not counted";
  const auto states = run.rows("JointState");
  int held = 0;
  for (int j = 1; j <= 4; ++j) {
    const auto rows = of_joint(states, j);
    for (const auto& r : rows) {
      held += (static_cast<int>(r.at("flags")) & 1) != 0 ? 1 : 0;
    }
    const int longest = longest_held_run(rows);
    report(name, "joint" + std::to_string(j) + "_longest_held_run", longest, "cycles");
    // Bit 0 is set when either TPDO of the drive is missing; each TPDO's own gap is at most 3
    // cycles (a longer one is a lost drive), so two interleaved gaps hold at most 6 samples.
    EXPECT_LE(longest, 6) << "a gap over 3 cycles must not be held";
  }
  report(name, "held_samples", held, "count");
  EXPECT_GT(held, 0);
  // Tolerated: no fault, unless a real gap over 3 cycles happened (then it is a bus fault).
  const auto safety = run.rows("SafetyState");
  const auto fault = first_after(
      safety, start_ns, [](const Row& r) { return r.at("state") == 5.0; }, "stamp_ns");
  if (fault) {
    // A bus fault from a real gap over 3 cycles, or a late-command quick stop (reason 3) when
    // this shared machine is overloaded; nothing else may come from dropped TPDOs.
    const double reason = fault->at("reason_code");
    EXPECT_TRUE(reason == 11.0 || reason == 3.0) << "reason " << reason;
    report(name, "fault_reason", reason, "code");
  } else {
    report(name, "fault_reason", 0, "code");
  }
  if (percent == "1") {
    EXPECT_FALSE(fault.has_value()) << "1 % dropped TPDOs must be tolerated";
  }
}

TEST(BadBus, OnePercentDroppedTpdosAreHeldCountedAndTolerated) { dropped_tpdos("1", 31); }

TEST(BadBus, TenPercentDroppedTpdosAreHeldAndCountedAndOnlyALongGapFaults) {
  dropped_tpdos("10", 32);
}

TEST(BadBus, DrivesFallingSilentStopTheArmWithABusFault) {
  const std::string name = "fault_bus_silent";
  FaultRun run(bus_case(name, 33, {"--stop-after-s", "5"}));
  ASSERT_TRUE(run.wait_for_state(2, 60s));
  std::this_thread::sleep_for(7s);
  ASSERT_TRUE(run.finish().has_value());

  std::optional<std::int64_t> silent_ns;
  std::istringstream log(run.log("arm_sim"));
  for (std::string line; std::getline(log, line);) {
    if (line.find("the drives fall silent") != std::string::npos) {
      silent_ns = log_line_time_ns(line);
    }
  }
  ASSERT_TRUE(silent_ns.has_value()) << "the injection did not happen";
  const auto from = static_cast<double>(*silent_ns);
  const auto states = run.rows("JointState");
  for (int j = 1; j <= 4; ++j) {
    const auto lost = first_after(of_joint(states, j), from,
                                  [](const Row& r) { return r.at("drive_state") == 255.0; });
    ASSERT_TRUE(lost.has_value()) << "joint " << j;
    const double ms = (lost->at("receive_ns") - from) * 1e-6;
    report_ms(name, "joint" + std::to_string(j) + "_drive_lost", ms);
    EXPECT_LE(ms, 5 * 50.0);
  }
  const auto fault = first_after(
      run.rows("SafetyState"), from, [](const Row& r) { return r.at("state") == 5.0; }, "stamp_ns");
  ASSERT_TRUE(fault.has_value());
  EXPECT_EQ(recording_gaps(run, from, fault->at("stamp_ns")), "") << "nothing lost up to the fault";
  report_ms(name, "supervisor_fault", (fault->at("stamp_ns") - from) * 1e-6);
  EXPECT_EQ(fault->at("reason_code"), 11.0);
  EXPECT_LE((fault->at("stamp_ns") - from) * 1e-6, 5 * 100.0);
}

TEST(BadBus, AnEmcyFromADriveFaultsTheArmNamingTheJoint) {
  const std::string name = "fault_bus_emcy";
  FaultRun run(bus_case(name, 34, {"--emcy-at-s", "5", "--emcy-node", "3"}));
  ASSERT_TRUE(run.wait_for_state(2, 60s));
  std::this_thread::sleep_for(7s);
  ASSERT_TRUE(run.finish().has_value());

  std::optional<std::int64_t> emcy_ns;
  std::istringstream log(run.log("arm_sim"));
  for (std::string line; std::getline(log, line);) {
    if (line.find("fault injection: drive 3 faults") != std::string::npos) {
      emcy_ns = log_line_time_ns(line);
    }
  }
  ASSERT_TRUE(emcy_ns.has_value()) << "the injection did not happen";
  const auto from = static_cast<double>(*emcy_ns);
  // Visible at the control rate in JointState: Fault reaction active (6) or Fault (7). The
  // 10 Hz GatewayStatus may miss it: the stop resets the fault within about 100 ms.
  const auto drive3 = of_joint(run.rows("JointState"), 3);
  const auto seen = first_after(drive3, from, [](const Row& r) {
    return r.at("drive_state") == 6.0 || r.at("drive_state") == 7.0;
  });
  ASSERT_TRUE(seen.has_value()) << "JointState never showed drive 3 in fault";
  report_ms(name, "joint_state_drive_fault", (seen->at("receive_ns") - from) * 1e-6);
  const auto fault = first_after(
      run.rows("SafetyState"), from - 5e6, [](const Row& r) { return r.at("state") == 5.0; },
      "stamp_ns");
  ASSERT_TRUE(fault.has_value());
  EXPECT_EQ(recording_gaps(run, from - 5e6, fault->at("stamp_ns")), "") << "nothing lost";
  const double fault_ms = (fault->at("stamp_ns") - from) * 1e-6;
  report_ms(name, "supervisor_fault", fault_ms);
  EXPECT_EQ(fault->at("reason_code"), 10.0);
  EXPECT_EQ(fault->at("offending_joint"), 3.0);
  EXPECT_LE(fault_ms, 5 * 100.0);
  const auto states = run.rows("JointState");
  for (int j = 1; j <= 4; ++j) {
    const auto off = first_after(of_joint(states, j), from,
                                 [](const Row& r) { return r.at("drive_state") != 4.0; });
    ASSERT_TRUE(off.has_value()) << "joint " << j << " stayed enabled";
    report_ms(name, "joint" + std::to_string(j) + "_left_operation_enabled",
              (off->at("receive_ns") - from) * 1e-6);
  }
}

TEST(BadBus, CorruptedWrongDlcUnknownAndDuplicatedFramesAreCountedAndNothingCrashes) {
  const std::string name = "fault_bus_garbage";
  FaultRun run(bus_case(
      name, 35,
      {"--tx-corrupt-percent", "1", "--tx-wrong-dlc-percent", "1", "--tx-unknown-id-percent", "1",
       "--tx-duplicate-percent", "1", "--fault-seed", "11"}));
  // Not necessarily RUNNING: a corrupted frame that decodes as a new EMCY code faults the run,
  // even before it starts (the documented reaction to an EMCY).
  std::this_thread::sleep_for(8s);
  const auto monitor = run.tool("mrac-monitor", {"--once"}, 20s);
  EXPECT_EQ(monitor.exit_code, 0) << monitor.output;
  const auto code = run.finish();
  ASSERT_TRUE(code.has_value()) << "the run hung";
  const std::string summary = read_file(run.out() + "/launch_summary.json");
  EXPECT_NE(summary.find("\"failed\": []"), std::string::npos) << summary;

  const auto gw = run.rows("GatewayStatus");
  ASSERT_GE(gw.size(), 40u);
  const auto& last = gw.back();
  for (const char* counter : {"invalid_frames", "unknown_frames"}) {
    report(name, counter, last.at(counter), "count");
  }
  report(name, "malformed_datagrams", last.at("malformed_datagrams"), "count");
  EXPECT_GT(last.at("invalid_frames") + last.at("malformed_datagrams"), 0.0);
  EXPECT_GT(last.at("unknown_frames"), 0.0);
  // The cycle went on to the end: GatewayStatus kept counting cycles.
  EXPECT_GT(last.at("cycles"), gw[gw.size() - 10].at("cycles"));
  const auto safety = run.rows("SafetyState");
  ASSERT_FALSE(safety.empty());
  // A corrupted TPDO payload is a plausible but wrong reading (CAN-ETH has no payload CRC): the
  // supervisor may fault on it (position, velocity or following-error limit, a statusword that
  // leaves Operation enabled: 19), which is safe; so may the gateway on a corrupted SDO answer
  // of its parameter audit (13) or heartbeat (15).
  report(name, "final_safety_state", safety.back().at("state"), "state");
  report(name, "final_reason_code", safety.back().at("reason_code"), "code");
  const int reason = static_cast<int>(safety.back().at("reason_code"));
  EXPECT_TRUE(safety.back().at("state") == 2.0 || (reason >= 5 && reason <= 11) || reason == 13 ||
              reason == 15 || reason == 19)
      << reason;
}

}  // namespace
}  // namespace mrac::test
