// mrac-arm-sim as a real process on CAN-ETH over loopback, driven by arm_sim_client (a plain
// CANopen master: libs/can + libs/drive codecs, not the gateway). docs/can-protocol.md.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "capture.hpp"
#include "mrac/can/bus_log.hpp"
#include "mrac/config/arm_config.hpp"
#include "mrac/sim/arm.hpp"
#include "process.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;

const std::string kSim = std::string(MRAC_BIN_DIR) + "/mrac-arm-sim";
const std::string kClient = std::string(MRAC_BIN_DIR) + "/arm_sim_client";
// The ideal arm: these tests compute what the encoders must read (no noise, no backlash).
const std::string kRobot = std::string(MRAC_SOURCE_DIR) + "/deploy/robots/arm4_ideal.yaml";

/// Two UDP ports (simulator, client) of this test process, from its PID.
struct Ports {
  std::uint16_t sim;
  std::uint16_t client;
  std::string sim_bus() const {
    return "caneth:" + std::to_string(sim) + "@127.0.0.1:" + std::to_string(client);
  }
  std::string client_bus() const {
    return "caneth:" + std::to_string(client) + "@127.0.0.1:" + std::to_string(sim);
  }
};
Ports test_ports() {
  const auto base =
      static_cast<std::uint16_t>(20000 + (static_cast<unsigned>(getpid()) % 3000) * 4);
  return {base, static_cast<std::uint16_t>(base + 1)};
}

/// `key=<unsigned>` from a summary or client line.
std::uint64_t field(const std::string& text, const std::string& key) {
  const std::regex pattern("(^|[\\s(])" + key + "=([0-9]+)");
  std::smatch match;
  if (!std::regex_search(text, match, pattern)) {
    ADD_FAILURE() << "no '" << key << "=' in:\n" << text;
    return 0;
  }
  return std::stoull(match[2]);
}

/// The line that starts with `prefix` and contains `node=<n>`.
std::string line_of(const std::string& text, const std::string& prefix, int node) {
  std::istringstream in(text);
  const std::string tag = prefix + " node=" + std::to_string(node) + " ";
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(tag, 0) == 0) {
      return line;
    }
  }
  ADD_FAILURE() << "no line '" << tag << "' in:\n" << text;
  return "";
}

std::string summary_of(const std::string& sim_log) {
  const auto at = sim_log.rfind("mrac-arm-sim summary: ");
  return at == std::string::npos ? std::string() : sim_log.substr(at);
}

/// The simulator plus one client run against it; the simulator is stopped by PID (SIGTERM).
struct SimRun {
  RunResult client;
  int sim_exit = -1;
  std::string sim_log;
  std::string summary;
};
SimRun run_against_sim(const std::string& dir, const Ports& ports,
                       const std::vector<std::string>& sim_args,
                       const std::vector<std::string>& client_args) {
  std::vector<std::string> sim_argv = {
      kSim, "--robot", kRobot, "--bus", ports.sim_bus(), "--timeout", "120", "--stats-interval-s",
      "1"};
  sim_argv.insert(sim_argv.end(), sim_args.begin(), sim_args.end());
  auto sim = ChildProcess::start(sim_argv, dir + "/sim.log");
  std::vector<std::string> client_argv = {kClient, "--bus", ports.client_bus()};
  client_argv.insert(client_argv.end(), client_args.begin(), client_args.end());
  SimRun result;
  result.client = run(client_argv, 90s, dir + "/client.log");
  result.sim_exit = sim.stop(5000ms);
  result.sim_log = read_file(dir + "/sim.log");
  result.summary = summary_of(result.sim_log);
  return result;
}

// 1 kHz: 200 periods of +1.5 V move every joint well inside its limits.
const std::vector<std::string> kE2eSimArgs = {"--rate", "1000"};

void expect_e2e_client_ok(const SimRun& r) {
  ASSERT_EQ(r.client.exit_code, 0) << r.client.output << "\n--- sim:\n" << r.sim_log;
  EXPECT_EQ(r.sim_exit, 0) << r.sim_log;
  EXPECT_EQ(field(r.summary, "bad_frames"), 0U) << r.summary;
  EXPECT_EQ(field(r.summary, "malformed_datagrams"), 0U);
  EXPECT_EQ(field(r.summary, "foreign_datagrams"), 0U);
}

TEST(ArmSimEndToEnd, PlainClientEnablesTheDrivesAndConstantVoltageMovesEveryJointUp) {
  const std::string dir = scratch_dir("arm_sim_e2e");
  const Ports ports = test_ports();
  const std::string csv = dir + "/cycles.csv";
  std::vector<std::string> sim_args = kE2eSimArgs;
  sim_args.insert(sim_args.end(), {"--bus-log", dir + "/bus.log"});
  const SimRun r = run_against_sim(
      dir, ports, sim_args, {"--mode", "e2e", "--volts", "1.5", "--cycles", "200", "--csv", csv});
  expect_e2e_client_ok(r);
  const std::string& out = r.client.output;

  // SDO 0x2000 reports the encoder resolutions of arm4.yaml.
  EXPECT_NE(out.find("resolution node=1 udeg=30000"), std::string::npos) << out;
  EXPECT_NE(out.find("resolution node=2 udeg=3500"), std::string::npos);
  EXPECT_NE(out.find("resolution node=3 udeg=3500"), std::string::npos);
  EXPECT_NE(out.find("resolution node=4 udeg=5500"), std::string::npos);
  const std::uint64_t enable_cycles = field(out, "enabled_after_cycles");

  // Operation enabled, +1.5 V applied, and every joint moved towards increasing counts.
  for (int node = 1; node <= 4; ++node) {
    const std::string final_line = line_of(out, "final", node);
    EXPECT_NE(final_line.find("statusword=0x0237 state=Operation enabled"), std::string::npos)
        << final_line;
    EXPECT_NE(final_line.find("voltage_mv=1500"), std::string::npos) << final_line;
    EXPECT_GT(field(final_line, "position"), 100U) << final_line;
    EXPECT_GT(field(final_line, "velocity"), 0U) << final_line;
  }

  // Every cycle's TPDOs equal the in-process experiment: the same arm, one period per SYNC,
  // velocity = delta counts / period.
  auto model = config::load_arm_model_file(kRobot);
  ASSERT_TRUE(model.has_value()) << model.error().message;
  sim::Arm reference(*model);
  std::array<std::int32_t, 4> previous{};
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  int rows = 0;
  for (int k = 1; k <= 200; ++k) {
    for (int j = 0; j < 4; ++j) {
      reference.set_command_v(j, 1.5);
      reference.set_brake(j, false);
    }
    reference.advance(0.001);
    const sim::JointVector current_a = reference.current_a();
    for (int j = 0; j < 4; ++j) {
      ASSERT_TRUE(std::getline(in, line)) << "cycle " << k;
      int cycle = 0, node = 0, statusword = 0, position = 0, velocity = 0, mv = 0, ma = 0;
      ASSERT_EQ(std::sscanf(line.c_str(), "%d,%d,%d,%d,%d,%d,%d", &cycle, &node, &statusword,
                            &position, &velocity, &mv, &ma),
                7)
          << line;
      const std::int32_t counts = reference.encoder_counts(j);
      ASSERT_EQ(position, counts) << "cycle " << k << " joint " << j + 1;
      ASSERT_EQ(velocity, (counts - previous[static_cast<std::size_t>(j)]) * 1000)
          << "cycle " << k << " joint " << j + 1;
      ASSERT_NEAR(ma, current_a(j) * 1000.0, 0.5) << "cycle " << k << " joint " << j + 1;
      previous[static_cast<std::size_t>(j)] = counts;
      ++rows;
    }
  }
  EXPECT_EQ(rows, 800);

  // The simulator ran one period per SYNC and logged every frame in candump -L form.
  EXPECT_EQ(field(r.summary, "syncs"), enable_cycles + 200) << r.summary;
  EXPECT_EQ(field(r.summary, "cycles"), enable_cycles + 200);
  std::ifstream log(dir + "/bus.log");
  std::uint64_t lines = 0, syncs = 0, tpdo1 = 0;
  for (std::string l; std::getline(log, l); ++lines) {
    auto record = can::parse_log_line(l);
    ASSERT_TRUE(record.has_value()) << l;
    syncs += record->frame.id == 0x080 ? 1U : 0U;
    tpdo1 += record->frame.id >= 0x181 && record->frame.id <= 0x184 ? 1U : 0U;
  }
  EXPECT_EQ(lines, field(r.summary, "frames_in") + field(r.summary, "frames_out"));
  EXPECT_EQ(syncs, enable_cycles + 200);
  EXPECT_EQ(tpdo1, 4 * (enable_cycles + 200));
}

TEST(ArmSimEndToEnd, TsharkDecodesTheTrafficAsCanEthCarryingCanopen) {
  if (!tshark_installed()) {
    GTEST_SKIP() << "tshark is not installed (deploy/test.sh installs it): no capture check";
  }
  const std::string dir = scratch_dir("arm_sim_tshark");
  const Ports ports = test_ports();
  const std::string port = std::to_string(ports.sim);
  const auto probe_port = static_cast<std::uint16_t>(ports.sim + 2);
  std::string error;
  auto capture = LoopbackCapture::start(
      dir, "udp port " + port + " or udp port " + std::to_string(probe_port), probe_port, error);
  ASSERT_TRUE(capture.has_value()) << error;
  const SimRun r = run_against_sim(dir, ports, kE2eSimArgs,
                                   {"--mode", "e2e", "--volts", "1.5", "--cycles", "20"});
  capture->stop();
  expect_e2e_client_ok(r);

  const RunResult decoded =
      capture->read({"-d", "udp.port==" + port + ",caneth", "-d", "can.subdissector,canopen",
                     "--disable-protocol", "autosar-nm", "-V"},
                    "decoded.txt");
  ASSERT_EQ(decoded.exit_code, 0) << decoded.output.substr(0, 2000);
  const std::string& v = decoded.output;
  // CAN-ETH (field names of Wireshark 4.0's caneth dissector) ...
  EXPECT_NE(v.find("Controller Area Network over Ethernet"), std::string::npos);
  EXPECT_NE(v.find("Magic: ISO11898"), std::string::npos);
  // ... carrying CANopen: SYNC, PDOs both ways, NMT, heartbeats (NMT error control), SDO.
  const std::uint64_t syncs = field(r.summary, "syncs");
  EXPECT_EQ(occurrences(v, "Type: SYNC\n"), syncs) << "every SYNC was captured and decoded";
  EXPECT_EQ(occurrences(v, "Type: PDO1 (rx)\n"), 4 * syncs) << "RPDO1 to every drive per cycle";
  EXPECT_EQ(occurrences(v, "Type: PDO1 (tx)\n"), 4 * syncs) << "TPDO1 of every drive per SYNC";
  EXPECT_EQ(occurrences(v, "Type: PDO2 (tx)\n"), 4 * syncs) << "TPDO2 of every drive per SYNC";
  EXPECT_NE(v.find("Type: NMT\n"), std::string::npos);
  EXPECT_NE(v.find("Command specifier: Start remote node (0x01)"), std::string::npos);
  EXPECT_GE(occurrences(v, "Type: NMT Error Control\n"), 4U) << "the drives' heartbeats";
  EXPECT_NE(v.find("State: Boot-up (0x00)"), std::string::npos);
  EXPECT_EQ(occurrences(v, "Type: Default-SDO (rx)\n"), 4U) << "SDO read of 0x2000 per drive";
  EXPECT_EQ(occurrences(v, "Type: Default-SDO (tx)\n"), 4U);
  EXPECT_NE(v.find("OD main-index: Manufacturer-specific profile area (0x2000)"),
            std::string::npos);
  EXPECT_EQ(v.find("Malformed"), std::string::npos) << "no frame the dissectors reject";
}

TEST(ArmSimHeartbeatConsumer, EveryDriveQuickStopsWithinTheConsumerTimeWhenTheMasterFallsSilent) {
  const std::string dir = scratch_dir("arm_sim_heartbeat");
  const Ports ports = test_ports();
  constexpr double kConsumerMs = 150.0;
  constexpr double kPeriodMs = 10.0;
  const SimRun r = run_against_sim(
      dir, ports, {"--rate", "100"},
      {"--mode", "heartbeat", "--consumer-ms", "150", "--producer-ms", "50", "--volts", "0.5",
       "--cycles", "20", "--period-ms", "10", "--observe-ms", "1000"});
  ASSERT_EQ(r.client.exit_code, 0) << r.client.output << "\n--- sim:\n" << r.sim_log;
  EXPECT_EQ(r.sim_exit, 0);
  const std::string& out = r.client.output;
  for (int node = 1; node <= 4; ++node) {
    const std::string reaction = line_of(out, "reaction", node);
    const std::regex after_ms("after_ms=([-0-9.]+)");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(reaction, m, after_ms)) << reaction;
    const double ms = std::stod(m[1]);
    std::printf(
        "drive %d: heartbeat consumer reaction (EMCY 0x8130) %.1f ms after the last "
        "master heartbeat (consumer %.0f ms, period %.0f ms)\n",
        node, ms, kConsumerMs, kPeriodMs);
    EXPECT_GE(ms, kConsumerMs - 5.0) << "not before the consumer time";
    EXPECT_LE(ms, 5.0 * (kConsumerMs + kPeriodMs)) << "within 5x (consumer time + one cycle)";
    // 0x6007 = 3 (quick stop) with 0x605A = 2: the ramp ends in Switch on disabled; the error
    // register keeps the warning bit (7) set, the brake holds the joint still.
    const std::string after = line_of(out, "after", node);
    EXPECT_NE(after.find("state=Switch on disabled"), std::string::npos) << after;
    EXPECT_NE(after.find("statusword=0x02C0"), std::string::npos) << after;
    EXPECT_NE(after.find("velocity=0 "), std::string::npos) << after;
    EXPECT_NE(after.find("voltage_mv=0 "), std::string::npos) << after;
  }
  // The physics did not freeze while the master was away: it free-ran on the held 0.5 V.
  EXPECT_NE(r.sim_log.find("free-running the physics"), std::string::npos) << r.sim_log;
  EXPECT_NE(r.sim_log.find("SYNC is back"), std::string::npos);
  EXPECT_GT(field(r.summary, "free_run_periods"), 10U) << r.summary;
  EXPECT_GT(field(line_of(out, "moved", 1), "counts"), 0U) << out;
}

TEST(ArmSimFuzz, HundredThousandRandomFramesAndDatagramsAreCountedAndSyncStillWorks) {
  const std::string dir = scratch_dir("arm_sim_fuzz");
  const Ports ports = test_ports();
  const SimRun r = run_against_sim(dir, ports, {"--rate", "1000"},
                                   {"--mode", "fuzz", "--seed", "20240611", "--count", "100000"});
  ASSERT_EQ(r.client.exit_code, 0) << r.client.output << "\n--- sim:\n" << r.sim_log;
  ASSERT_EQ(r.sim_exit, 0) << "the simulator survived and stopped cleanly:\n" << r.sim_log;
  const std::string& out = r.client.output;
  EXPECT_NE(out.find("sync_answered=5 of 5"), std::string::npos) << out;
  const std::string& s = r.summary;
  ASSERT_FALSE(s.empty()) << r.sim_log;
  std::printf("client: %s\nsimulator: %s\n", out.c_str(), s.c_str());

  // Every datagram the client sent reached the simulator's decoder or is a counted kernel drop
  // (the raw ones go out from the client's bus socket, the simulator's peer).
  EXPECT_EQ(field(s, "foreign_datagrams"), 0U);
  const std::uint64_t sent = field(out, "raw_datagrams") + field(out, "datagrams_sent");
  const std::uint64_t drops = field(s, "kernel_drops");
  EXPECT_EQ(field(s, "datagrams_in") + drops, sent);
  EXPECT_EQ(field(out, "inputs"), 100000U);
  const std::uint64_t frames = field(s, "frames_in");
  EXPECT_EQ(frames,
            field(s, "syncs") + field(s, "accepted") + field(s, "ignored") + field(s, "bad_frames"))
      << "each frame counted once, by kind";
  EXPECT_EQ(field(s, "bad_frames"),
            field(s, "not_classic") + field(s, "wrong_dlc") + field(s, "bad_content"));
  if (drops == 0) {
    EXPECT_EQ(field(s, "malformed_datagrams"), field(out, "malformed"));
    EXPECT_EQ(frames, field(out, "frames") + field(out, "frames_sent"));
    EXPECT_EQ(field(s, "not_classic"), field(out, "not_classic"));
  } else {
    EXPECT_LE(field(s, "malformed_datagrams"), field(out, "malformed"));
    EXPECT_LE(frames, field(out, "frames") + field(out, "frames_sent"));
  }
  EXPECT_GT(field(s, "malformed_datagrams"), 10000U);
  EXPECT_GT(field(s, "wrong_dlc"), 1000U);
  EXPECT_GT(field(s, "bad_content"), 100U);
}

/// TPDOs the client missed in their cycle, and those that came late (in the next cycle).
std::pair<std::uint64_t, std::uint64_t> missing_and_late_tpdos(const std::string& out) {
  std::uint64_t missing = 0;
  std::uint64_t late = 0;
  for (int node = 1; node <= 4; ++node) {
    const std::string line = line_of(out, "observe", node);
    missing += field(line, "tpdo1_missing") + field(line, "tpdo2_missing");
    late += field(line, "tpdo_late");
  }
  return {missing, late};
}

TEST(ArmSimFaultInjection, DroppedTpdosAndAnInjectedEmcyReachTheMaster) {
  const std::string dir = scratch_dir("arm_sim_inject_drop_emcy");
  const SimRun r = run_against_sim(dir, test_ports(),
                                   {"--rate", "100", "--drop-tpdo-percent", "10", "--fault-seed",
                                    "7", "--emcy-at-s", "1.0", "--emcy-node", "3"},
                                   {"--mode", "observe", "--cycles", "200", "--period-ms", "10"});
  ASSERT_EQ(r.client.exit_code, 0) << r.client.output << "\n--- sim:\n" << r.sim_log;
  const std::string& out = r.client.output;
  const std::uint64_t dropped = field(r.summary, "tpdo_dropped");
  const std::uint64_t sent = 8 * field(r.summary, "cycles");
  EXPECT_GT(dropped, sent / 20) << r.summary;  // 10 % +- a generous 5 %
  EXPECT_LT(dropped, sent * 3 / 20) << r.summary;
  const auto [missing, late] = missing_and_late_tpdos(out);
  const std::uint64_t lost = missing - std::min(missing, late);
  EXPECT_GT(lost, 1600U / 25) << out;  // of 200 cycles x 8 TPDOs
  EXPECT_LT(lost, 1600U / 5) << out;
  EXPECT_LE(lost, dropped) << "every TPDO the master lost was dropped on purpose";
  for (int node = 1; node <= 4; ++node) {
    const std::string line = line_of(out, "observe", node);
    if (node == 3) {
      EXPECT_NE(line.find("last_emcy=0x8210 state=Fault"), std::string::npos) << line;
      EXPECT_EQ(field(line, "emcy_count"), 1U) << line;
    } else {
      EXPECT_NE(line.find("state=Operation enabled"), std::string::npos) << line;
      EXPECT_EQ(field(line, "emcy_count"), 0U) << line;
    }
  }
  EXPECT_NE(r.sim_log.find("fault injection: drive 3 faults (EMCY 0x8210)"), std::string::npos);
}

TEST(ArmSimFaultInjection, StopAfterMakesTheDrivesFallSilentWhileThePhysicsGoesOn) {
  const std::string dir = scratch_dir("arm_sim_inject_silence");
  const SimRun r = run_against_sim(dir, test_ports(), {"--rate", "100", "--stop-after-s", "1.0"},
                                   {"--mode", "observe", "--cycles", "200", "--period-ms", "10"});
  ASSERT_EQ(r.client.exit_code, 0) << r.client.output << "\n--- sim:\n" << r.sim_log;
  const std::uint64_t silent_from = field(r.client.output, "silent_from_cycle");
  EXPECT_GT(silent_from, 10U) << r.client.output;
  EXPECT_LT(silent_from, 150U) << "at least 50 silent cycles at the end";
  EXPECT_GT(field(r.summary, "muted_frames"), 8U * 50U) << r.summary;
  EXPECT_GE(field(r.summary, "cycles"), 200U) << "SYNC still runs the physics";
}

TEST(ArmSimCli, StopsByItselfAfterMaxCyclesAndAfterTimeout) {
  const std::string dir = scratch_dir("arm_sim_bounded");
  const SimRun r = run_against_sim(dir, test_ports(), {"--rate", "1000", "--max-cycles", "30"},
                                   {"--mode", "e2e", "--cycles", "200", "--timeout-s", "10"});
  EXPECT_NE(r.client.exit_code, 0) << "the simulator went away mid-run";
  EXPECT_EQ(r.sim_exit, 0) << r.sim_log;
  EXPECT_EQ(field(r.summary, "cycles"), 30U) << r.sim_log;
  EXPECT_NE(r.sim_log.find("stopping (--max-cycles)"), std::string::npos) << r.sim_log;

  const auto timed =
      run({kSim, "--bus", test_ports().sim_bus(), "--timeout", "0.3"}, 20s, dir + "/timeout.log");
  EXPECT_EQ(timed.exit_code, 0) << timed.output;
  EXPECT_NE(timed.output.find("stopping (--timeout)"), std::string::npos) << timed.output;
  EXPECT_NE(timed.output.find("mrac-arm-sim summary: cycles=0 "), std::string::npos);
}

TEST(ArmSimCli, BadArgumentsExitTwoWithTheReason) {
  const std::string dir = scratch_dir("arm_sim_cli");
  const auto bad_bus = run({kSim, "--bus", "caneth:nonsense"}, 20s, dir + "/bus.log");
  EXPECT_EQ(bad_bus.exit_code, 2) << bad_bus.output;
  EXPECT_NE(bad_bus.output.find("caneth:nonsense"), std::string::npos) << bad_bus.output;
  const auto bad_rate = run({kSim, "--rate", "0"}, 20s, dir + "/rate.log");
  EXPECT_EQ(bad_rate.exit_code, 2) << bad_rate.output;
  EXPECT_NE(bad_rate.output.find("--rate"), std::string::npos) << bad_rate.output;
  const auto unknown = run({kSim, "--no-such-option"}, 20s, dir + "/unknown.log");
  EXPECT_EQ(unknown.exit_code, 2) << unknown.output;
}

TEST(ArmSimCli, BadRobotFileExitsTwoNamingTheFileAndKey) {
  const std::string dir = scratch_dir("arm_sim_bad_robot");
  const std::string robot = dir + "/robot.yaml";
  std::string yaml = read_file(kRobot);
  const std::string key = "gear_ratio: 53";
  yaml.replace(yaml.find(key), key.size(), "gear_ratio: -53");
  std::ofstream(robot) << yaml;
  const auto result =
      run({kSim, "--robot", robot, "--bus", test_ports().sim_bus()}, 20s, dir + "/sim.log");
  EXPECT_EQ(result.exit_code, 2) << result.output;  // bad input (docs/operations.md)
  EXPECT_NE(result.output.find(robot), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("gear_ratio"), std::string::npos) << result.output;
}

}  // namespace
}  // namespace mrac::test
