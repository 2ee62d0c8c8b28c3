// Wireshark sees the system (docs/operations.md): a tshark capture of lo during a short run, then
// the RTPS dissector shows our topic and type names in discovery and the CAN-ETH datagrams
// decode as CANopen (SYNC, PDOs, heartbeats). The command lines are docs/operations.md's.
#include <gtest/gtest.h>

#include <csignal>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "capture.hpp"
#include "process.hpp"
#include "system_run.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;

constexpr unsigned kSalt = 74;

// "<a>\t<b>" lines of `tshark -T fields` as (a, b) pairs, comma-separated values split.
std::set<std::pair<std::string, std::string>> field_pairs(const std::string& output) {
  std::set<std::pair<std::string, std::string>> out;
  std::istringstream lines(output);
  for (std::string line; std::getline(lines, line);) {
    const auto tab = line.find('\t');
    if (tab == std::string::npos) {
      continue;
    }
    std::istringstream as(line.substr(0, tab));
    std::istringstream bs(line.substr(tab + 1));
    std::string a;
    std::string b;
    while (std::getline(as, a, ',') && std::getline(bs, b, ',')) {
      out.emplace(a, b);
    }
  }
  return out;
}

TEST(Wireshark, DiscoveryShowsOurTopicAndTypeNamesAndCanEthDecodesAsCanopen) {
  if (!tshark_installed()) {
    GTEST_SKIP() << "tshark is not installed (deploy/test.sh installs it)";
  }
  // SystemRun's domain for this salt (system_run.cpp), known before the run starts.
  const unsigned domain = test_domain_id(kSalt * 17 + 3);
  const unsigned first_port = 7400 + 250 * domain;
  const std::string dir = scratch_dir("wireshark_capture");
  std::string error;
  // The domain's RTPS ports, and the CAN-ETH ports SystemRun picks (20000-39999).
  auto capture =
      LoopbackCapture::start(dir,
                             "udp portrange " + std::to_string(first_port) + "-" +
                                 std::to_string(first_port + 249) + " or udp portrange 20000-39999",
                             static_cast<std::uint16_t>(first_port + 249), error);
  ASSERT_TRUE(capture.has_value()) << error;
  std::string gateway_log;
  std::vector<std::string> bus_logs;
  {
    SystemRun run({"wireshark_system",
                   {"--trajectory", "sine:T=4", "--duration", "4", "--set", "bus_log=true"},
                   kSalt});
    ASSERT_EQ(run.domain(), domain);
    EXPECT_TRUE(run.launcher().wait_for(60s).has_value()) << run.launch_log();
    gateway_log = read_file(run.out() + "/logs/gateway.log");
    bus_logs = {run.out() + "/bus_gateway.log", run.out() + "/bus_arm_sim.log"};
  }
  capture->stop();

  // RTPS discovery (SEDP) of our domain: every topic with its type.
  const std::string domain_ports = "udp.dstport >= " + std::to_string(first_port) +
                                   " && udp.dstport <= " + std::to_string(first_port + 249);
  const RunResult rtps =
      capture->read({"-Y", "rtps.param.topicName && " + domain_ports, "-T", "fields", "-e",
                     "rtps.param.topicName", "-e", "rtps.param.typeName"},
                    "rtps.txt");
  ASSERT_EQ(rtps.exit_code, 0) << rtps.output.substr(0, 2000);
  const auto names = field_pairs(rtps.output);
  for (const char* topic :
       {"JointState", "JointCommand", "JointSetpoint", "ControllerStatus", "SafetyState",
        "MotionRequest", "MotionResult", "SafetyCommand", "GatewayStatus"}) {
    EXPECT_TRUE(names.contains({topic, std::string("mrac::msg::") + topic}))
        << topic << " not in discovery: " << rtps.output.substr(0, 2000);
  }

  // CAN-ETH between the gateway and the simulator, decoded as CANopen.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(gateway_log, m,
                                std::regex("drives on caneth:([0-9]+)@127\\.0\\.0\\.1:([0-9]+)")))
      << gateway_log.substr(0, 2000);
  const std::string gw_port = m[1];
  const std::string sim_port = m[2];
  const RunResult can = capture->read(
      {"-d", "udp.port==" + gw_port + ",caneth", "-d", "udp.port==" + sim_port + ",caneth", "-d",
       "can.subdissector,canopen", "-Y", "canopen && udp.port==" + gw_port, "-T", "fields", "-e",
       "can.id", "-e", "canopen.function_code"},
      "canopen.txt");
  ASSERT_EQ(can.exit_code, 0) << can.output.substr(0, 2000);
  std::set<std::string> frames;  // "<can.id> <function code>" seen
  for (const auto& [id, fc] : field_pairs(can.output)) {
    frames.insert(id + " " + fc);
  }
  // can.id is printed in hex, canopen.function_code as 0x%08x.
  EXPECT_TRUE(frames.contains("0x00000080 0x00000001")) << "no SYNC: " << can.output.substr(0, 999);
  for (int node = 1; node <= 4; ++node) {
    char tpdo1[32];
    char rpdo1[32];
    char heartbeat[32];
    std::snprintf(tpdo1, sizeof(tpdo1), "0x%08x 0x00000003", 0x180 + node);
    std::snprintf(rpdo1, sizeof(rpdo1), "0x%08x 0x00000004", 0x200 + node);
    std::snprintf(heartbeat, sizeof(heartbeat), "0x%08x 0x0000000e", 0x700 + node);
    EXPECT_TRUE(frames.contains(tpdo1)) << "node " << node << ": no TPDO1";
    EXPECT_TRUE(frames.contains(rpdo1)) << "node " << node << ": no RPDO1";
    EXPECT_TRUE(frames.contains(heartbeat)) << "node " << node << ": no heartbeat";
  }
  std::printf("CANopen (can.id function_code) kinds seen: %zu\n", frames.size());

  // The launch key bus_log: a candump -L log per side, "(<s>.<us>) <iface> <id>#<data>".
  const std::regex candump_line(R"(\([0-9]+\.[0-9]{6}\) (can0|caneth0) [0-9A-F]{3}#[0-9A-F]*)");
  for (const auto& path : bus_logs) {
    std::istringstream lines(read_file(path));
    std::size_t good = 0;
    std::size_t bad = 0;
    for (std::string line; std::getline(lines, line);) {
      (std::regex_match(line, candump_line) ? good : bad) += 1;
    }
    std::printf("%s: %zu candump -L lines, %zu others\n", path.c_str(), good, bad);
    EXPECT_GT(good, 400U) << path << ": a 4 s run at 100 Hz has SYNCs and PDOs";
    EXPECT_EQ(bad, 0U) << path;
    // can-utils is one of deploy/lib/setup.sh's packages, as tshark is: missing, it is a failure.
    if (std::system("command -v log2asc > /dev/null 2>&1") != 0) {
      ADD_FAILURE() << "log2asc not found: install can-utils (deploy/test.sh does)";
      continue;
    }
    const RunResult asc =
        run({"/usr/bin/env", "log2asc", "-I", path, "-O", path + ".asc", "can0", "caneth0"}, 30s,
            path + ".log2asc.txt");
    EXPECT_EQ(asc.exit_code, 0) << asc.output;
    EXPECT_GT(occurrences(read_file(path + ".asc"), " Rx "), 400U)
        << "log2asc (can-utils) read " << path;
  }
}

}  // namespace
}  // namespace mrac::test
