// docs/can-protocol.md, "Only the peer is heard": a CAN-ETH endpoint accepts datagrams only from its configured peer. While the system
// is RUNNING, a probe on loopback sends (a) SDO writes 0x6007 = 0 and 0x1016 sub 1 = 0 and
// (b) RPDOs at +5 V to the drives' (arm simulator's) port, and (c) fake TPDOs (a drive in Fault,
// far away) and heartbeats (pre-operational) to the gateway's port, for a second, from another
// port on 127.0.0.1 and from the peer's own port on 127.0.0.2. None of it reaches a decoder: the
// joints stay on their setpoints, the simulator counts and reports the foreign datagrams, its
// bus log holds no probe frame, the recording has no gap and the run stays RUNNING.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <regex>
#include <sstream>
#include <thread>
#include <utility>
#include <vector>

#include "fault_run.hpp"
#include "mrac/can/bus_log.hpp"
#include "mrac/can/caneth_codec.hpp"
#include "mrac/common/clock.hpp"
#include "mrac/drive/cia301.hpp"
#include "mrac/drive/pdo.hpp"
#include "mrac/drive/sdo.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;
constexpr double kDegPerRad = 57.29577951308232;
constexpr int kRunning = 2;
constexpr std::uint8_t kDrives = 4;
constexpr std::uint32_t kLoopback2 = 0x7F000002;  // 127.0.0.2, also on lo
constexpr std::uint16_t kFaultStatusword = 0x0008;
constexpr std::int32_t kFarAway_counts = 1'000'000;

/// A UDP socket of the probe: unbound (127.0.0.1, an ephemeral port) or bound to `ipv4:port`.
class ProbeSocket {
 public:
  explicit ProbeSocket(std::uint32_t ipv4 = 0, std::uint16_t port = 0)
      : fd_(socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0)) {
    ok_ = fd_ >= 0;
    if (ok_ && ipv4 != 0) {
      sockaddr_in local{};
      local.sin_family = AF_INET;
      local.sin_port = htons(port);
      local.sin_addr.s_addr = htonl(ipv4);
      ok_ = bind(fd_, reinterpret_cast<const sockaddr*>(&local), sizeof(local)) == 0;
    }
  }
  ~ProbeSocket() {
    if (fd_ >= 0) {
      close(fd_);
    }
  }
  ProbeSocket(const ProbeSocket&) = delete;
  ProbeSocket& operator=(const ProbeSocket&) = delete;
  ProbeSocket(ProbeSocket&&) = delete;
  ProbeSocket& operator=(ProbeSocket&&) = delete;

  bool ok() const { return ok_; }
  /// One CAN-ETH datagram with `frames` to 127.0.0.1:`port`; false when it was not sent.
  bool send(std::uint16_t port, const std::vector<can::CanFrame>& frames) const {
    std::array<std::uint8_t, can::kCanEthMaxDatagramBytes> bytes{};
    const std::size_t size = can::encode_datagram(frames, bytes);
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(port);
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    return sendto(fd_, bytes.data(), size, 0, reinterpret_cast<const sockaddr*>(&to), sizeof(to)) ==
           static_cast<ssize_t>(size);
  }

 private:
  int fd_;
  bool ok_ = false;
};

drive::SdoRequest sdo_write(std::uint16_t index, std::uint8_t sub_index, std::uint8_t size_bytes) {
  drive::SdoRequest request;
  request.type = drive::SdoRequestType::kDownload;
  request.index = index;
  request.sub_index = sub_index;
  request.value = 0;
  request.size_bytes = size_bytes;
  return request;
}

/// (a): no reaction to connection loss, no heartbeat consumer, on every drive.
std::vector<can::CanFrame> sdo_probe() {
  std::vector<can::CanFrame> frames;
  for (std::uint8_t node = 1; node <= kDrives; ++node) {
    frames.push_back(drive::encode_sdo_request(node, sdo_write(0x6007, 0, 2)));
    frames.push_back(drive::encode_sdo_request(node, sdo_write(0x1016, 1, 4)));
  }
  return frames;
}

/// (b): enable operation at +5 V on every drive.
std::vector<can::CanFrame> rpdo_probe() {
  std::vector<can::CanFrame> frames;
  for (std::uint8_t node = 1; node <= kDrives; ++node) {
    frames.push_back(drive::encode_rpdo1(
        node, drive::Rpdo1{.controlword = 0x000F, .target_voltage_mv = drive::kMaxVoltage_mV}));
  }
  return frames;
}

/// (c): every drive in Fault, far away, and pre-operational.
std::vector<can::CanFrame> fake_drive_frames() {
  std::vector<can::CanFrame> frames;
  for (std::uint8_t node = 1; node <= kDrives; ++node) {
    frames.push_back(drive::encode_tpdo1(
        node, drive::Tpdo1{.statusword = kFaultStatusword, .position_counts = kFarAway_counts}));
    frames.push_back(drive::encode_tpdo2(node, drive::Tpdo2{.velocity_counts_s = 100'000}));
    frames.push_back(drive::encode_heartbeat(node, drive::NmtState::kPreOperational));
  }
  return frames;
}

/// The simulator's and the gateway's CAN-ETH ports, from the simulator's start-up line.
std::optional<std::pair<std::uint16_t, std::uint16_t>> bus_ports(const std::string& sim_log) {
  const std::regex line("simulating 4 drives on caneth:([0-9]+)@127\\.0\\.0\\.1:([0-9]+)");
  std::smatch m;
  if (!std::regex_search(sim_log, m, line)) {
    return std::nullopt;
  }
  return std::pair{static_cast<std::uint16_t>(std::stoul(m[1])),
                   static_cast<std::uint16_t>(std::stoul(m[2]))};
}

/// `key=<n>` from the simulator's summary line (its last one), or -1.
double summary_field(const std::string& sim_log, const std::string& key) {
  const auto at = sim_log.rfind("mrac-arm-sim summary: ");
  if (at == std::string::npos) {
    return -1;
  }
  const std::regex pattern("[ (]" + key + "=([0-9]+)");
  std::smatch m;
  const std::string summary = sim_log.substr(at);
  return std::regex_search(summary, m, pattern) ? std::stod(m[1]) : -1;
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) {
    ++n;
  }
  return n;
}

/// Largest |JointState - JointSetpoint| of the same joint and cycle received in [from, to).
struct Following {
  double max_error_deg = 0.0;
  int samples = 0;
};
Following following_error(const std::vector<Row>& states, const std::vector<Row>& setpoints,
                          double from_ns, double to_ns) {
  std::map<std::pair<int, double>, double> setpoint_rad;  // (joint, seq) -> position
  for (const auto& r : setpoints) {
    setpoint_rad[{static_cast<int>(r.at("joint_id")), r.at("seq")}] = r.at("position_rad");
  }
  Following out;
  for (const auto& r : states) {
    if (r.at("receive_ns") < from_ns || r.at("receive_ns") >= to_ns) {
      continue;
    }
    const auto it = setpoint_rad.find({static_cast<int>(r.at("joint_id")), r.at("seq")});
    if (it == setpoint_rad.end()) {
      continue;
    }
    out.max_error_deg =
        std::max(out.max_error_deg, std::abs(r.at("position_rad") - it->second) * kDegPerRad);
    ++out.samples;
  }
  return out;
}

/// Frames like the probe's in the simulator's bus log (what it received and sent), stamped in
/// [from, to) (the gateway's first commands may saturate at +5 V).
int probe_frames_in_bus_log(const std::string& bus_log, double from_ns, double to_ns) {
  int found = 0;
  std::istringstream in(bus_log);
  for (std::string line; std::getline(in, line);) {
    auto record = can::parse_log_line(line);
    const auto stamp_ns = record ? static_cast<double>(record->wall_time_ns) : 0.0;
    if (!record || stamp_ns < from_ns || stamp_ns >= to_ns) {
      continue;
    }
    const can::CanFrame& f = record->frame;
    for (std::uint8_t node = 1; node <= kDrives; ++node) {
      drive::SdoRequest sdo;
      if (drive::decode_sdo_request(f, node, sdo) == drive::DecodeStatus::kOk &&
          sdo.type == drive::SdoRequestType::kDownload && sdo.value == 0 &&
          ((sdo.index == 0x6007 && sdo.sub_index == 0) ||
           (sdo.index == 0x1016 && sdo.sub_index == 1))) {
        ++found;
      }
      drive::Rpdo1 rpdo;
      if (drive::decode_rpdo1(f, node, rpdo) == drive::DecodeStatus::kOk &&
          rpdo.target_voltage_mv == drive::kMaxVoltage_mV) {
        ++found;
      }
    }
  }
  return found;
}

TEST(CanEthProbe, ForeignSdoRpdoTpdoAndHeartbeatDatagramsAreCountedAndChangeNothing) {
  const std::string name = "fault_caneth_probe";
  FaultRunOptions options(
      name, {"--law", "mrac", "--trajectory", "hold", "--duration", "60", "--rate", "100"}, 41);
  options.arm_sim_args = {"--bus-log", "${out}/arm_sim_bus.log"};
  FaultRun run(options);
  ASSERT_TRUE(run.wait_for_state(kRunning, 60s)) << run.log("arm_sim");
  const auto ports = bus_ports(run.log("arm_sim"));
  ASSERT_TRUE(ports.has_value()) << run.log("arm_sim");
  const auto [sim_port, gateway_port] = *ports;
  const ProbeSocket other_port;                            // 127.0.0.1:<ephemeral>
  const ProbeSocket as_gateway(kLoopback2, gateway_port);  // the simulator's peer port
  const ProbeSocket as_sim(kLoopback2, sim_port);          // the gateway's peer port
  ASSERT_TRUE(other_port.ok() && as_gateway.ok() && as_sim.ok()) << "no probe socket on lo";
  std::this_thread::sleep_for(2s);  // settled on the held setpoints

  // (a) and (b) to the simulator, (c) to the gateway: a datagram every 2 ms for 1 s.
  const auto sdo = sdo_probe();
  const auto rpdo = rpdo_probe();
  const auto fake = fake_drive_frames();
  const auto probe_start_ns = static_cast<double>(realtime_ns());
  int to_sim = 0;
  int to_gateway = 0;
  int not_sent = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < 500; ++i) {
    std::this_thread::sleep_until(start + i * 2ms);
    const ProbeSocket& to_sim_from = i % 2 == 0 ? other_port : as_gateway;
    const ProbeSocket& to_gateway_from = i % 2 == 0 ? other_port : as_sim;
    const bool sent_sim = to_sim_from.send(sim_port, i % 50 == 0 ? sdo : rpdo);
    const bool sent_gateway = to_gateway_from.send(gateway_port, fake);
    to_sim += sent_sim ? 1 : 0;
    to_gateway += sent_gateway ? 1 : 0;
    not_sent += (sent_sim ? 0 : 1) + (sent_gateway ? 0 : 1);
  }
  const auto probe_end_ns = static_cast<double>(realtime_ns());
  std::this_thread::sleep_for(2s);  // the simulator's burst ends after 1 s of quiet
  const auto observed_until_ns = static_cast<double>(realtime_ns());
  ASSERT_TRUE(run.finish().has_value()) << "the run hung";
  EXPECT_EQ(not_sent, 0);
  report(name, "datagrams_to_sim", to_sim, "count");
  report(name, "datagrams_to_gateway", to_gateway, "count");

  // The joints stayed on their setpoints, as before the probe.
  const auto states = run.rows("JointState");
  const auto setpoints = run.rows("JointSetpoint");
  const Following before =
      following_error(states, setpoints, probe_start_ns - 1.5e9, probe_start_ns);
  const Following during = following_error(states, setpoints, probe_start_ns, observed_until_ns);
  report(name, "max_following_error_before", before.max_error_deg, "deg");
  report(name, "max_following_error_during", during.max_error_deg, "deg");
  EXPECT_GT(before.samples, 4 * 100);
  EXPECT_GT(during.samples, 4 * 200) << "JointState followed the real arm through the probe";
  EXPECT_LT(during.max_error_deg, 1.0);

  // The simulator counted and reported them: once per burst in its log, and in its summary.
  const std::string sim_log = run.log("arm_sim");
  const double foreign = summary_field(sim_log, "foreign_datagrams");
  const double kernel_drops = summary_field(sim_log, "kernel_drops");
  report(name, "sim_foreign_datagrams", foreign, "count");
  EXPECT_GT(foreign, 0.0) << sim_log;
  if (kernel_drops == 0.0) {
    EXPECT_EQ(foreign, to_sim) << "every probe datagram counted";
  }
  EXPECT_EQ(count_of(sim_log, "datagrams from a sender other than the peer"), 1U) << sim_log;
  EXPECT_EQ(count_of(sim_log, "foreign datagrams stopped"), 1U) << sim_log;
  EXPECT_EQ(summary_field(sim_log, "malformed_datagrams"), 0.0) << "nothing foreign was decoded";
  EXPECT_EQ(probe_frames_in_bus_log(read_file(run.out() + "/arm_sim_bus.log"), probe_start_ns,
                                    observed_until_ns),
            0)
      << "a probe frame reached the drives";

  // The gateway ignored the fake drives: nothing lost, never out of RUNNING.
  EXPECT_EQ(recording_gaps(run, probe_start_ns, probe_end_ns, false), "");
  const auto safety = run.rows("SafetyState");
  const auto left_running = first_after(
      safety, probe_start_ns - 1e9,
      [](const Row& r) { return static_cast<int>(r.at("state")) != kRunning; }, "stamp_ns");
  const bool left_before_the_end =
      left_running.has_value() && left_running->at("stamp_ns") < observed_until_ns;
  EXPECT_FALSE(left_before_the_end)
      << "state " << left_running->at("state") << " reason " << left_running->at("reason_code");
  const auto gw = run.rows("GatewayStatus");
  ASSERT_FALSE(gw.empty());
  const auto at_start = first_after(gw, probe_start_ns, [](const Row&) { return true; });
  const auto after = first_after(gw, observed_until_ns - 0.3e9, [](const Row&) { return true; });
  ASSERT_TRUE(at_start.has_value() && after.has_value());
  const auto gateway_foreign = after->find("foreign_datagrams");
  ASSERT_NE(gateway_foreign, after->end()) << "GatewayStatus has no foreign_datagrams";
  report(name, "gateway_foreign_datagrams", gateway_foreign->second, "count");
  EXPECT_GT(gateway_foreign->second, 0.0);
  EXPECT_LE(gateway_foreign->second, to_gateway);
  for (const char* counter : {"invalid_frames", "unknown_frames", "malformed_datagrams"}) {
    EXPECT_EQ(after->at(counter), at_start->at(counter)) << counter;
  }
  for (int d = 0; d < kDrives; ++d) {
    const std::string drive = "drives_" + std::to_string(d) + "_";
    EXPECT_EQ(after->at(drive + "drive_state"), 4.0) << "drive " << d + 1 << " operation enabled";
    EXPECT_EQ(after->at(drive + "tpdo_gaps"), at_start->at(drive + "tpdo_gaps")) << d + 1;
  }
}

}  // namespace
}  // namespace mrac::test
