// Zero allocations on one joint controller's whole sample path after warm-up (docs/performance.md): the
// JointSetpoint and JointState callbacks, the input checks, MRAC's step() and the DDS writes
// of JointCommand (and of ControllerStatus every status period), with real DDS on UDP
// loopback (udp_profile.hpp) and a reader in another process (an in-process reader would be served
// on the writing thread, and Fast DDS 2.9.1's keyed reader history allocates per received sample).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <thread>

#include "alloc_counter.hpp"
#include "joint_node.hpp"
#include "mrac/common/clock.hpp"
#include "mrac/config/control_config.hpp"
#include "process.hpp"
#include "udp_profile.hpp"

namespace mrac::test {
namespace {

constexpr double kRateHz = 1000.0;
constexpr int kJoint = 2;
constexpr std::uint64_t kWarmUp = 500;
constexpr std::uint64_t kCounted = 200;

dds::ParticipantConfig participant_config(const char* name, unsigned domain,
                                          const std::string& profile) {
  dds::ParticipantConfig pc;
  pc.profile_file = profile;
  pc.domain_id = domain;
  pc.name = name;
  return pc;
}

// The reader process: once it saw JointCommand seq kWarmUp + kCounted or later, exits 0 if some
// of the counted commands (seq kWarmUp + 1 .. kWarmUp + kCounted) arrived, else 1; 1 after 30 s.
// Not all of them: the loop QoS is best effort and keep-last, and the counted cycles run back to
// back, so a reader's listener may see only the newest of a burst (41 of 200 in a loaded run).
[[noreturn]] void read_commands(unsigned domain, const std::string& profile) {
  auto participant =
      dds::Participant::create(participant_config("perf-joint-alloc-reader", domain, profile));
  if (!participant) {
    _exit(2);
  }
  std::atomic<std::uint64_t> last{0};
  std::atomic<std::uint64_t> counted_seen{0};
  dds::SubscriberCallbacks<msg::JointCommand> on_command;
  on_command.on_sample = [&](const msg::JointCommand& c, const dds::SampleMeta&) {
    if (c.seq() > kWarmUp && c.seq() <= kWarmUp + kCounted) {
      counted_seen.fetch_add(1);
    }
    last.store(c.seq());
  };
  auto reader = dds::Subscriber<msg::JointCommand>::create(
      **participant, dds::loop_qos(std::chrono::milliseconds(1)), on_command);
  if (!reader) {
    _exit(3);
  }
  for (int i = 0; i < 3000 && last.load() < kWarmUp + kCounted; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::fprintf(stderr, "reader: last JointCommand seq %llu, %llu of the %llu counted ones\n",
               static_cast<unsigned long long>(last.load()),
               static_cast<unsigned long long>(counted_seen.load()),
               static_cast<unsigned long long>(kCounted));
  _exit(last.load() >= kWarmUp + kCounted && counted_seen.load() > 0 ? 0 : 1);
}

TEST(JointAlloc, SamplePathAllocatesNothingAfterWarmUp) {
  // Arrange: a reader process, then a real participant and the node.
  const unsigned domain = test_domain_id(11);
  const std::string profile = udp_loopback_profile(scratch_dir("perf_joint_alloc"));
  const pid_t reader = fork();  // before this process uses DDS
  ASSERT_GE(reader, 0);
  if (reader == 0) {
    read_commands(domain, profile);
  }
  auto participant =
      dds::Participant::create(participant_config("perf-joint-alloc", domain, profile));
  ASSERT_TRUE(participant) << participant.error().message;
  auto gains =
      config::load_control_config_file(std::string(MRAC_SOURCE_DIR) + "/deploy/control/paper.yaml");
  ASSERT_TRUE(gains) << gains.error().message;
  auto law =
      control::JointLaw::create(control::LawId::kMrac, gains->joints[kJoint - 1], 1.0 / kRateHz);
  ASSERT_TRUE(law) << law.error().message;
  joint::JointNodeConfig config;
  config.joint_id = kJoint;
  config.rate_hz = kRateHz;
  joint::JointNode node(**participant, config, std::move(*law));
  ASSERT_TRUE(node.configure());

  msg::JointState state;
  state.joint_id(kJoint);
  state.drive_state(4);  // Operation enabled (after the first 100 warm-up cycles)
  state.flags(2);        // every drive enabled: the law runs
  msg::JointSetpoint setpoint;
  setpoint.joint_id(kJoint);
  const dds::SampleMeta gateway{0, 0, 0x6a7e, 0};
  const dds::SampleMeta planner{0, 0, 0x91a2, 0};
  const auto cycle = [&](std::uint64_t seq) {
    const double t_s = static_cast<double>(seq) / kRateHz;
    setpoint.seq(seq);
    setpoint.position_rad(0.2 * std::sin(t_s));
    setpoint.velocity_rad_s(0.2 * std::cos(t_s));
    setpoint.acceleration_rad_s2(-0.2 * std::sin(t_s));
    setpoint.stamp_ns(realtime_ns());
    node.on_setpoint(setpoint, planner);
    state.seq(seq);
    state.position_rad(0.19 * std::sin(t_s));
    state.velocity_rad_s(0.19 * std::cos(t_s));
    state.stamp_ns(realtime_ns());
    state.sync_stamp_ns(state.stamp_ns());
    node.on_state(state, gateway);
  };
  // Warm-up: 100 cycles 20 ms apart with the drive not yet enabled, so that the reader matches
  // meanwhile (the node waits: a JointState gap of more than 10 periods on an enabled drive
  // would make it resynchronise and stay silent for 1 s); then enabled, back to back.
  std::uint64_t seq = 0;
  state.drive_state(2);  // Ready to switch on
  state.flags(0);
  while (seq < 100) {
    cycle(++seq);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  state.drive_state(4);
  state.flags(2);
  while (seq < kWarmUp) {
    cycle(++seq);
  }
  ASSERT_GT(node.counters().commands_sent, 0U) << "the node never commanded in the warm-up";
  const auto sent_before = node.counters().commands_sent;

  // Act: 200 more cycles (10 ControllerStatus writes among them) under the counter.
  std::uint64_t allocations = 0;
  {
    CountAllocations counter;
    for (std::uint64_t i = 0; i < kCounted; ++i) {
      cycle(++seq);
    }
    allocations = counter.count();
  }

  // Assert
  EXPECT_EQ(allocations, 0U);
  EXPECT_EQ(node.counters().commands_sent, sent_before + kCounted);
  EXPECT_EQ(node.counters().rejected_states, 0U);
  EXPECT_EQ(node.counters().missing_setpoints, 0U);
  // The counted cycles ran back to back over best-effort UDP, so the reader may have lost the
  // last few (it read up to seq 641 of 700 once, in a loaded CI run, and then waited 30 s for
  // 700). Keep commanding, paced and uncounted, until the reader has decided.
  int status = -1;
  pid_t done = 0;
  for (int i = 0; i < 400 && done == 0; ++i) {
    cycle(++seq);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    done = waitpid(reader, &status, WNOHANG);
  }
  if (done == 0) {
    done = waitpid(reader, &status, 0);
  }
  ASSERT_EQ(done, reader);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)  // the commands went out over DDS
      << "reader status " << status;
}

TEST(JointAlloc, CounterSeesAnAllocation) {
  CountAllocations counter;
  auto* volatile p = new int(7);
  delete p;
  EXPECT_GE(counter.count(), 1U);
}

}  // namespace
}  // namespace mrac::test
