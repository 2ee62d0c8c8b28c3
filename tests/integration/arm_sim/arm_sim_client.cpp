// A plain CANopen master for the arm_sim integration tests: libs/can and the libs/drive codecs
// only, not the gateway. Modes:
//   e2e        NMT start, SDO read of 0x2000, the CiA 402 enable sequence, then N SYNC + RPDO
//              cycles at a constant voltage; prints the TPDO feedback (and a CSV per cycle).
//   heartbeat  writes 0x1016, produces the master heartbeat, enables the drives, then goes
//              silent (no heartbeat, no SYNC) and times each drive's EMCY 0x8130 reaction.
//   fuzz       sends seeded random frames and raw datagrams, then checks that SYNC is still
//              answered; prints what it sent, so that the test can check the simulator's counts.
//   observe    holds the drives enabled at 0 V for N paced cycles and reports TPDO gaps, EMCY
//              and silence (for the simulator's fault-injection options).
// Prints `key=value` lines for the test to parse; exit 0 on success.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <array>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "mrac/can/bus_uri.hpp"
#include "mrac/can/can_bus.hpp"
#include "mrac/can/caneth_codec.hpp"
#include "mrac/drive/cia301.hpp"
#include "mrac/drive/drive_proxy.hpp"
#include "mrac/drive/pdo.hpp"
#include "mrac/drive/sdo_client.hpp"
#include "mrac/service/cli_checks.hpp"
#include "mrac/service/options.hpp"

namespace {

using namespace mrac;
using drive::CanFrame;

constexpr int kDrives = 4;
constexpr std::int64_t kMs = 1'000'000;

std::uint8_t node_of(int index) { return static_cast<std::uint8_t>(index + 1); }
std::size_t at(int index) { return static_cast<std::size_t>(index); }

[[noreturn]] void die(const std::string& message) {
  std::printf("error=%s\n", message.c_str());
  std::fflush(stdout);
  std::exit(1);
}

class Master {
 public:
  Master(std::unique_ptr<can::CanBus> bus) : bus_(std::move(bus)) {
    for (int i = 0; i < kDrives; ++i) {
      proxies_.emplace_back(node_of(i), drive::Mapping::kDefault);
    }
  }

  can::CanBus& bus() { return *bus_; }
  drive::DriveProxy& proxy(int i) { return proxies_[at(i)]; }

  void set_heartbeat(bool on, int period_ms) {
    heartbeat_on_ = on;
    heartbeat_period_ns_ = period_ms * kMs;
    next_heartbeat_ns_ = 0;
  }
  std::int64_t last_heartbeat_ns() const { return last_heartbeat_ns_; }

  /// Sends `frames` (plus the master heartbeat when due) in one datagram.
  void send(std::vector<CanFrame> frames) {
    const std::int64_t now = can::monotonic_now_ns();
    if (heartbeat_on_ && now >= next_heartbeat_ns_) {
      frames.push_back(
          drive::encode_heartbeat(drive::kMasterNodeId, drive::NmtState::kOperational));
      next_heartbeat_ns_ = now + heartbeat_period_ns_;
      last_heartbeat_ns_ = now;
    }
    if (!frames.empty() && bus_->send_batch(frames) != can::BusStatus::kOk) {
      die("send_batch failed");
    }
  }

  /// Receives for up to `timeout_ns` (0: what is waiting), handing frames to the proxies and
  /// to `on_frame`. Stops early when `done()` turns true.
  template <class OnFrame, class Done>
  void receive_for(std::int64_t timeout_ns, OnFrame on_frame, Done done) {
    const std::int64_t deadline = can::monotonic_now_ns() + timeout_ns;
    can::ReceivedFrame received;
    while (!done()) {
      send({});  // keeps the heartbeat going
      const std::int64_t left = deadline - can::monotonic_now_ns();
      const std::int64_t wait = std::clamp<std::int64_t>(left, 0, 5 * kMs);
      if (bus_->receive(received, std::chrono::nanoseconds(wait)) == can::BusStatus::kOk) {
        const auto cob = drive::classify(received.frame.id);
        if (cob.node_id >= 1 && cob.node_id <= kDrives) {
          proxies_[cob.node_id - 1U].handle(received.frame, received.stamp_ns);
        }
        on_frame(received);
      } else if (left <= 0) {
        return;
      }
    }
  }

  void wait_for_heartbeats(std::int64_t timeout_ns) {
    std::array<bool, kDrives> seen{};
    receive_for(
        timeout_ns,
        [&](const can::ReceivedFrame& r) {
          const auto cob = drive::classify(r.frame.id);
          if (cob.type == drive::CobType::kHeartbeat && cob.node_id >= 1 &&
              cob.node_id <= kDrives) {
            seen[cob.node_id - 1U] = true;
          }
        },
        [&] { return seen[0] && seen[1] && seen[2] && seen[3]; });
    for (int i = 0; i < kDrives; ++i) {
      if (!seen[at(i)]) {
        die("no heartbeat from drive " + std::to_string(i + 1));
      }
    }
  }

  std::uint32_t sdo(int index, bool write, std::uint16_t object, std::uint8_t sub,
                    std::uint32_t value, std::uint8_t size) {
    drive::SdoClient client(node_of(index), 500 * kMs);
    const std::int64_t now = can::monotonic_now_ns();
    auto request =
        write ? client.write(object, sub, value, size, now) : client.read(object, sub, now);
    send({*request});
    receive_for(
        600 * kMs,
        [&](const can::ReceivedFrame& r) {
          if (r.frame.id == drive::kSdoResponseBase + node_of(index)) {
            client.handle(r.frame);
          }
          client.tick(can::monotonic_now_ns());
        },
        [&] { return !client.busy(); });
    if (client.status() != drive::SdoClientStatus::kDone) {
      die("SDO " + std::to_string(object) + " to drive " + std::to_string(index + 1) +
          " failed, abort code " + std::to_string(static_cast<std::uint32_t>(client.abort_code())));
    }
    return client.value();
  }

  /// RPDO1 of every drive (when given) and SYNC in one datagram, then waits for every TPDO.
  /// Returns false when some TPDO did not come within `timeout_ns`.
  bool cycle(const std::optional<std::array<drive::Rpdo1, kDrives>>& rpdos,
             std::int64_t timeout_ns = 500 * kMs) {
    std::vector<CanFrame> frames;
    if (rpdos) {
      for (int i = 0; i < kDrives; ++i) {
        frames.push_back(drive::encode_rpdo1(node_of(i), (*rpdos)[at(i)]));
      }
    }
    frames.push_back(drive::encode_sync());
    std::array<unsigned, kDrives> seen{};
    send(frames);
    receive_for(
        timeout_ns,
        [&](const can::ReceivedFrame& r) {
          const auto cob = drive::classify(r.frame.id);
          if (cob.node_id >= 1 && cob.node_id <= kDrives) {
            if (cob.type == drive::CobType::kTpdo1) {
              seen[cob.node_id - 1U] |= 1U;
            } else if (cob.type == drive::CobType::kTpdo2) {
              seen[cob.node_id - 1U] |= 2U;
            }
          }
        },
        [&] { return seen[0] == 3 && seen[1] == 3 && seen[2] == 3 && seen[3] == 3; });
    for (auto& p : proxies_) {
      p.close_cycle();
    }
    return seen[0] == 3 && seen[1] == 3 && seen[2] == 3 && seen[3] == 3;
  }

  /// Runs the enable sequence with 0 V; returns the cycles it took. `tolerant`: a cycle with
  /// missing TPDOs is not an error (for a bus with injected faults).
  int enable(int max_cycles, bool tolerant = false) {
    for (int k = 1; k <= max_cycles; ++k) {
      std::array<drive::Rpdo1, kDrives> rpdos{};
      for (int i = 0; i < kDrives; ++i) {
        rpdos[at(i)] = {proxies_[at(i)].next_controlword(drive::DriveRequest::kEnableOperation), 0};
      }
      if (!cycle(rpdos, tolerant ? 50 * kMs : 500 * kMs) && !tolerant) {
        die("missing TPDOs during the enable sequence");
      }
      bool all = true;
      for (auto& p : proxies_) {
        all &= p.reached(drive::DriveRequest::kEnableOperation);
      }
      if (all) {
        return k;
      }
    }
    die("the drives did not reach Operation enabled");
  }

 private:
  std::unique_ptr<can::CanBus> bus_;
  std::vector<drive::DriveProxy> proxies_;
  bool heartbeat_on_ = false;
  std::int64_t heartbeat_period_ns_ = 50 * kMs;
  std::int64_t next_heartbeat_ns_ = 0;
  std::int64_t last_heartbeat_ns_ = 0;
};

void print_feedback(const char* tag, Master& m) {
  for (int i = 0; i < kDrives; ++i) {
    const auto& p = m.proxy(i);
    const auto& fb = p.feedback();
    std::printf(
        "%s node=%d statusword=0x%04X state=%s position=%d velocity=%d voltage_mv=%d "
        "current_ma=%d\n",
        tag, i + 1, fb.statusword, p.state() ? drive::to_string(*p.state()) : "none",
        fb.position_counts, fb.velocity_counts_s, fb.voltage_mv, fb.current_ma);
  }
}

int run_e2e(Master& m, double volts, int cycles, const std::string& csv_path) {
  m.wait_for_heartbeats(5000 * kMs);
  for (int i = 0; i < kDrives; ++i) {
    std::printf("resolution node=%d udeg=%u\n", i + 1, m.sdo(i, false, 0x2000, 0, 0, 0));
  }
  m.send({drive::encode_nmt(drive::NmtCommand::kStart, 0)});
  std::printf("enabled_after_cycles=%d\n", m.enable(20));
  print_feedback("start", m);
  std::ofstream csv(csv_path.empty() ? "/dev/null" : csv_path);
  csv << "cycle,node,statusword,position_counts,velocity_counts_s,voltage_mv,current_ma\n";
  const auto mv = drive::voltage_to_mv(volts);
  for (int k = 1; k <= cycles; ++k) {
    std::array<drive::Rpdo1, kDrives> rpdos{};
    rpdos.fill({0x000F, mv});
    if (!m.cycle(rpdos)) {
      die("cycle " + std::to_string(k) + ": missing TPDOs");
    }
    for (int i = 0; i < kDrives; ++i) {
      const auto& fb = m.proxy(i).feedback();
      csv << k << ',' << i + 1 << ',' << fb.statusword << ',' << fb.position_counts << ','
          << fb.velocity_counts_s << ',' << fb.voltage_mv << ',' << fb.current_ma << '\n';
    }
  }
  print_feedback("final", m);
  return 0;
}

int run_heartbeat(Master& m, int consumer_ms, int producer_ms, double volts, int cycles,
                  int period_ms, int observe_ms) {
  m.wait_for_heartbeats(5000 * kMs);
  const std::uint32_t consumer =
      (std::uint32_t{drive::kMasterNodeId} << 16) | static_cast<std::uint32_t>(consumer_ms);
  for (int i = 0; i < kDrives; ++i) {
    m.sdo(i, true, 0x1016, 1, consumer, 4);
  }
  m.set_heartbeat(true, producer_ms);
  m.send({drive::encode_nmt(drive::NmtCommand::kStart, 0)});
  std::printf("enabled_after_cycles=%d\n", m.enable(20));
  const auto mv = drive::voltage_to_mv(volts);
  auto next = std::chrono::steady_clock::now();
  for (int k = 0; k < cycles; ++k) {
    std::array<drive::Rpdo1, kDrives> rpdos{};
    rpdos.fill({0x000F, mv});
    if (!m.cycle(rpdos)) {
      die("missing TPDOs while driving");
    }
    next += std::chrono::milliseconds(period_ms);
    std::this_thread::sleep_until(next);
  }
  print_feedback("before", m);
  std::array<std::int32_t, kDrives> before{};
  for (int i = 0; i < kDrives; ++i) {
    before[at(i)] = m.proxy(i).feedback().position_counts;
  }
  // The master dies: no heartbeat, no SYNC, no RPDO from now on.
  m.set_heartbeat(false, producer_ms);
  const std::int64_t silent_since = m.last_heartbeat_ns();
  std::array<std::int64_t, kDrives> reaction_ns{-1, -1, -1, -1};
  m.receive_for(
      observe_ms * kMs,
      [&](const can::ReceivedFrame& r) {
        drive::Emcy emcy;
        if (drive::decode_emcy(r.frame, emcy) == drive::DecodeStatus::kOk && emcy.node_id >= 1 &&
            emcy.node_id <= kDrives && emcy.error_code == drive::emcy::kHeartbeatError &&
            reaction_ns[emcy.node_id - 1U] < 0) {
          reaction_ns[emcy.node_id - 1U] = r.stamp_ns - silent_since;
        }
      },
      [] { return false; });
  int reacted = 0;
  for (int i = 0; i < kDrives; ++i) {
    std::printf("reaction node=%d emcy=0x8130 after_ms=%.3f\n", i + 1,
                static_cast<double>(reaction_ns[at(i)]) / 1e6);
    reacted += reaction_ns[at(i)] >= 0 ? 1 : 0;
  }
  // SYNC again (still no heartbeat) to read what the drives did; two cycles so that the
  // velocity shows a held joint.
  for (int k = 0; k < 2; ++k) {
    if (!m.cycle(std::nullopt)) {
      die("no TPDOs after the master came back");
    }
  }
  print_feedback("after", m);
  for (int i = 0; i < kDrives; ++i) {
    std::printf("moved node=%d counts=%d\n", i + 1,
                m.proxy(i).feedback().position_counts - before[at(i)]);
  }
  return reacted == kDrives ? 0 : 1;
}

/// Holds the drives in Operation enabled at 0 V for `cycles` paced cycles, tolerating missing
/// frames, and reports what arrived: TPDO gaps, EMCY codes, and when the bus fell silent.
int run_observe(Master& m, int cycles, int period_ms) {
  m.wait_for_heartbeats(5000 * kMs);
  m.send({drive::encode_nmt(drive::NmtCommand::kStart, 0)});
  std::printf("enabled_after_cycles=%d\n", m.enable(50, true));
  std::array<std::uint64_t, kDrives> emcy_before{};
  for (int i = 0; i < kDrives; ++i) {
    emcy_before[at(i)] = m.proxy(i).emcy_count();
  }
  std::array<std::uint64_t, kDrives> tpdo1_before{}, tpdo2_before{}, late_before{};
  const auto late = [&](int i) {  // a TPDO after its cycle closed shows up as a duplicate
    return m.proxy(i).tpdo1_gap().duplicates + m.proxy(i).tpdo2_gap().duplicates;
  };
  for (int i = 0; i < kDrives; ++i) {
    tpdo1_before[at(i)] = m.proxy(i).tpdo1_gap().missed;
    tpdo2_before[at(i)] = m.proxy(i).tpdo2_gap().missed;
    late_before[at(i)] = late(i);
  }
  std::uint64_t frames = 0;
  int silent_from = -1;  // the first cycle of the silent run that lasts to the end
  auto next = std::chrono::steady_clock::now();
  for (int k = 1; k <= cycles; ++k) {
    std::uint64_t frames_this_cycle = 0;
    std::vector<CanFrame> out;
    for (int i = 0; i < kDrives; ++i) {
      out.push_back(drive::encode_rpdo1(node_of(i), {0x000F, 0}));
    }
    out.push_back(drive::encode_sync());
    m.send(out);
    next += std::chrono::milliseconds(period_ms);
    const auto left = next - std::chrono::steady_clock::now();
    m.receive_for(
        std::chrono::duration_cast<std::chrono::nanoseconds>(left).count(),
        [&](const can::ReceivedFrame&) { ++frames_this_cycle; }, [] { return false; });
    for (int i = 0; i < kDrives; ++i) {
      m.proxy(i).close_cycle();
    }
    frames += frames_this_cycle;
    if (frames_this_cycle == 0 && silent_from < 0) {
      silent_from = k;
    } else if (frames_this_cycle > 0) {
      silent_from = -1;
    }
  }
  for (int i = 0; i < kDrives; ++i) {
    const auto& p = m.proxy(i);
    std::printf(
        "observe node=%d tpdo1_missing=%llu tpdo2_missing=%llu tpdo_late=%llu emcy_count=%llu "
        "last_emcy=0x%04X state=%s\n",
        i + 1, static_cast<unsigned long long>(p.tpdo1_gap().missed - tpdo1_before[at(i)]),
        static_cast<unsigned long long>(p.tpdo2_gap().missed - tpdo2_before[at(i)]),
        static_cast<unsigned long long>(late(i) - late_before[at(i)]),
        static_cast<unsigned long long>(p.emcy_count() - emcy_before[at(i)]), p.last_emcy_code(),
        p.state() ? drive::to_string(*p.state()) : "none");
  }
  std::printf("frames_received=%llu silent_from_cycle=%d\n",
              static_cast<unsigned long long>(frames), silent_from);
  return 0;
}

/// Seeded random input for the fuzz mode: frames the drives may act on, and raw datagrams.
class Fuzzer {
 public:
  explicit Fuzzer(std::uint64_t seed) : rng_(seed) {}

  CanFrame frame() {
    CanFrame f;
    static constexpr std::array<std::uint32_t, 14> kInteresting = {
        0x000, 0x080, 0x200, 0x201, 0x202, 0x203, 0x204,
        0x601, 0x602, 0x603, 0x604, 0x77F, 0x701, 0x181};
    const int kind = pick(0, 99);
    if (kind < 10) {
      f.extended = true;
      f.id = static_cast<std::uint32_t>(pick(0, 0x1FFFFFFF));
    } else if (kind < 60) {
      f.id = kInteresting[static_cast<std::size_t>(pick(0, kInteresting.size() - 1))];
    } else {
      f.id = static_cast<std::uint32_t>(pick(0, 0x7FF));
    }
    f.rtr = pick(0, 19) == 0;
    f.dlc = static_cast<std::uint8_t>(pick(0, 8));
    if (!f.rtr) {
      for (std::uint8_t b = 0; b < f.dlc; ++b) {
        f.data[b] = static_cast<std::uint8_t>(pick(0, 255));
      }
    }
    return f;
  }

  /// Random bytes, or a valid datagram with a few bytes changed, cut or appended.
  std::vector<std::uint8_t> raw_datagram() {
    std::vector<std::uint8_t> bytes;
    if (pick(0, 2) == 0) {
      bytes.resize(static_cast<std::size_t>(pick(0, 300)));
      for (auto& b : bytes) {
        b = static_cast<std::uint8_t>(pick(0, 255));
      }
      return bytes;
    }
    std::vector<CanFrame> frames(static_cast<std::size_t>(pick(1, 16)));
    for (auto& f : frames) {
      f = frame();
    }
    bytes.resize(can::kCanEthMaxDatagramBytes);
    bytes.resize(can::encode_datagram(frames, bytes));
    const int mutations = pick(1, 3);
    for (int i = 0; i < mutations && !bytes.empty(); ++i) {
      switch (pick(0, 3)) {
        case 0:
          bytes[static_cast<std::size_t>(pick(0, bytes.size() - 1))] ^=
              static_cast<std::uint8_t>(1U << pick(0, 7));
          break;
        case 1:
          bytes.resize(static_cast<std::size_t>(pick(0, bytes.size() - 1)));
          break;
        case 2:
          bytes.push_back(static_cast<std::uint8_t>(pick(0, 255)));
          break;
        default:
          bytes[static_cast<std::size_t>(pick(0, 9))] = static_cast<std::uint8_t>(pick(0, 255));
          break;
      }
    }
    return bytes;
  }

  int pick(std::size_t lo, std::size_t hi) {
    return static_cast<int>(std::uniform_int_distribution<std::size_t>(lo, hi)(rng_));
  }

 private:
  std::mt19937_64 rng_;
};

struct FuzzTally {
  std::uint64_t inputs = 0;
  std::uint64_t datagrams = 0;
  std::uint64_t malformed = 0;
  std::uint64_t frames = 0;
  std::uint64_t not_classic = 0;
};

int run_fuzz(Master& m, std::uint16_t sim_port, std::uint64_t seed, std::uint64_t count) {
  m.wait_for_heartbeats(5000 * kMs);
  m.send({drive::encode_nmt(drive::NmtCommand::kStart, 0)});
  if (!m.cycle(std::nullopt)) {
    die("no TPDOs before the flood");
  }
  // From the master's own socket: the simulator decodes only datagrams from its peer's port.
  const int raw_fd = m.bus().poll_fd();
  sockaddr_in sim{};
  sim.sin_family = AF_INET;
  sim.sin_port = htons(sim_port);
  sim.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  Fuzzer fuzz(seed);
  FuzzTally tally;
  std::array<CanFrame, can::kCanEthMaxFrames> decoded{};
  // Flow control: an SDO read of 0x2000 every kProbeEvery datagrams, answered once the
  // simulator has read everything before it, keeps the kernel's receive queue from overflowing.
  constexpr std::uint64_t kProbeEvery = 100;
  std::uint64_t probes_answered = 0;
  const auto probe = [&](int index) {
    drive::SdoRequest request;
    request.index = 0x2000;
    m.send({drive::encode_sdo_request(node_of(index), request)});
    bool answered = false;
    m.receive_for(
        100 * kMs,
        [&](const can::ReceivedFrame& r) {
          const auto& d = r.frame.data;
          answered |= r.frame.id == drive::kSdoResponseBase + node_of(index) && r.frame.dlc == 8 &&
                      d[0] == 0x43 && d[1] == 0x00 && d[2] == 0x20 && d[3] == 0x00;
        },
        [&] { return answered; });
    probes_answered += answered ? 1U : 0U;
  };
  const auto send_raw = [&](const std::vector<std::uint8_t>& bytes) {
    const auto sent = sendto(raw_fd, bytes.data(), bytes.size(), 0,
                             reinterpret_cast<const sockaddr*>(&sim), sizeof(sim));
    if (sent != static_cast<ssize_t>(bytes.size())) {
      die("sendto failed");
    }
    ++tally.datagrams;
    if (tally.datagrams % kProbeEvery == 0) {
      probe(static_cast<int>(tally.datagrams / kProbeEvery % kDrives));
    }
    const auto result = can::decode_datagram(bytes, decoded);
    if (result.status != can::DatagramStatus::kOk) {
      ++tally.malformed;
      return;
    }
    tally.frames += result.count;
    for (std::size_t i = 0; i < result.count; ++i) {
      tally.not_classic += decoded[i].extended || decoded[i].rtr ? 1U : 0U;
    }
  };
  std::vector<CanFrame> batch;
  std::size_t batch_target = 1;
  std::vector<std::uint8_t> bytes(can::kCanEthMaxDatagramBytes);
  for (; tally.inputs < count; ++tally.inputs) {
    if (fuzz.pick(0, 1) == 0) {
      send_raw(fuzz.raw_datagram());
      continue;
    }
    batch.push_back(fuzz.frame());
    if (batch.size() >= batch_target) {
      bytes.resize(can::kCanEthMaxDatagramBytes);
      bytes.resize(can::encode_datagram(batch, bytes));
      send_raw(bytes);
      batch.clear();
      batch_target = static_cast<std::size_t>(fuzz.pick(1, 16));
    }
  }
  if (!batch.empty()) {
    bytes.resize(can::kCanEthMaxDatagramBytes);
    bytes.resize(can::encode_datagram(batch, bytes));
    send_raw(bytes);
  }
  // Whatever the flood did to the drives, a reset node brings them back; then SYNC must work.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  m.receive_for(
      0, [](const can::ReceivedFrame&) {}, [] { return false; });
  m.send({drive::encode_nmt(drive::NmtCommand::kResetNode, 0)});
  m.wait_for_heartbeats(3000 * kMs);
  m.send({drive::encode_nmt(drive::NmtCommand::kStart, 0)});
  int answered = 0;
  for (int k = 0; k < 5; ++k) {
    answered += m.cycle(std::nullopt) ? 1 : 0;
  }
  const auto stats = m.bus().stats();
  std::printf(
      "fuzz seed=%llu inputs=%llu raw_datagrams=%llu malformed=%llu frames=%llu "
      "not_classic=%llu\n",
      static_cast<unsigned long long>(seed), static_cast<unsigned long long>(tally.inputs),
      static_cast<unsigned long long>(tally.datagrams),
      static_cast<unsigned long long>(tally.malformed),
      static_cast<unsigned long long>(tally.frames),
      static_cast<unsigned long long>(tally.not_classic));
  std::printf("client datagrams_sent=%llu frames_sent=%llu\n",
              static_cast<unsigned long long>(stats.datagrams_sent),
              static_cast<unsigned long long>(stats.frames_sent));
  std::printf("probes_answered=%llu\n", static_cast<unsigned long long>(probes_answered));
  std::printf("sync_answered=%d of 5\n", answered);
  return answered == 5 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"arm_sim test client: a plain CANopen master on CAN-ETH"};
  std::string mode = "e2e";
  std::string bus_uri;
  double volts = 1.5;
  int cycles = 200;
  std::string csv;
  int consumer_ms = 150;
  int producer_ms = 50;
  int period_ms = 10;
  int observe_ms = 1000;
  std::uint64_t seed = 1;
  std::uint64_t count = 100000;
  double timeout_s = 60.0;
  app.add_option("--mode", mode)->check(CLI::IsMember({"e2e", "heartbeat", "fuzz", "observe"}));
  app.add_option("--bus", bus_uri)->required();
  app.add_option("--volts", volts)->check(mrac::service::finite_range(-10.0, 10.0));
  app.add_option("--cycles", cycles)->check(CLI::Range(1, 10'000'000));
  app.add_option("--csv", csv);
  app.add_option("--consumer-ms", consumer_ms)->check(CLI::Range(1, 65535));
  app.add_option("--producer-ms", producer_ms)->check(CLI::Range(1, 65535));
  app.add_option("--period-ms", period_ms)->check(CLI::Range(1, 10'000));
  app.add_option("--observe-ms", observe_ms)->check(CLI::Range(0, 600'000));
  app.add_option("--seed", seed);
  app.add_option("--count", count)->check(CLI::Range(1, 100'000'000));
  app.add_option("--timeout-s", timeout_s)->check(mrac::service::finite_range(1.0, 3600.0));
  if (const int code = mrac::service::parse_cli(app, argc, argv); code >= 0) {
    return code;
  }
  alarm(static_cast<unsigned>(timeout_s));  // bounded whatever happens
  auto uri = can::parse_bus_uri(bus_uri);
  auto bus = can::open_bus(bus_uri);
  if (!uri || !bus) {
    die(bus ? uri.error().message : bus.error().message);
  }
  Master master(std::move(*bus));
  int code = 1;
  if (mode == "e2e") {
    code = run_e2e(master, volts, cycles, csv);
  } else if (mode == "heartbeat") {
    code = run_heartbeat(master, consumer_ms, producer_ms, volts, cycles, period_ms, observe_ms);
  } else if (mode == "observe") {
    code = run_observe(master, cycles, period_ms);
  } else {
    const auto& caneth = std::get<can::CanEthUri>(*uri);
    code = run_fuzz(master, caneth.peer_port, seed, count);
  }
  std::printf("result=%s\n", code == 0 ? "ok" : "failed");
  return code;
}
