// A rogue JointCommand writer for the security tests (docs/security.md): it follows the
// gateway's cycle when it can read JointState, and writes a command for --joint-id in the
// partition of --partition-joint each cycle (or every 10 ms when it sees no cycle) for
// --duration-s seconds. With --secure and --security-role it is whoever those files say.
//   security_rogue --joint-id 2 --partition-joint 2 [--state-partition-joint N] [--voltage V]
//                  [--repartition-joint M] [--name mrac-joint-2] --duration-s S --domain D
//                  [--secure DIR ...]
// --repartition-joint moves the writer's publisher into partition jointM after 0.5 s
// (set_qos): a writer made where its permissions allow it, then moved where they do not; its
// commands carry the joint of the partition it is in (--joint-id is ignored).
// At the end it prints one line
//   ROGUE participants=<discovered> states=<JointState read> matched=<readers matched>
//         written=<commands written>
// and exits 0; exit 1 when the participant or a DDS entity cannot be made (the message says
// why), 2 for bad arguments.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <thread>

#include "mrac/common/clock.hpp"
#include "mrac/dds/publisher.hpp"
#include "mrac/dds/subscriber.hpp"
#include "mrac/dds/topics.hpp"
#include "mrac/service/cli_checks.hpp"
#include "mrac/service/dds_setup.hpp"
#include "mrac/service/options.hpp"
#include "mrac/service/signals.hpp"

namespace msg = mrac::msg;
namespace mdds = mrac::dds;
using namespace std::chrono_literals;

int main(int argc, char** argv) {
  CLI::App app{"a rogue JointCommand writer"};
  mrac::service::CommonOptions common;
  mrac::service::add_common_options(app, common);
  int joint_id = 2;
  int partition_joint = 2;
  int state_partition_joint = 0;
  double duration_s = 2.0;
  double voltage_v = 4.9;
  std::string name = "security_rogue";
  int repartition_joint = 0;
  app.add_option("--joint-id", joint_id, "joint_id of the commands")->check(CLI::Range(1, 4));
  app.add_option("--partition-joint", partition_joint, "the commands' partition jointN")
      ->check(CLI::Range(1, 4));
  app.add_option("--state-partition-joint", state_partition_joint,
                 "read JointState in partition jointN (0: the default partition)")
      ->check(CLI::Range(0, 4));
  app.add_option("--voltage", voltage_v, "the commands' voltage, V")
      ->check(mrac::service::finite_range(-5.0, 5.0));
  app.add_option("--name", name, "participant name");
  app.add_option("--repartition-joint", repartition_joint,
                 "after 0.5 s, move the writer into partition jointM (0: never)")
      ->check(CLI::Range(0, 4));
  app.add_option("--duration-s", duration_s)->check(mrac::service::finite_range(0.1, 60.0));
  if (const int code = mrac::service::parse_cli(app, argc, argv); code >= 0) {
    return code;
  }
  mrac::service::install_stop_handlers();
  std::atomic<int> participants{0};
  mrac::service::CommonOptions options = common;
  auto participant = [&]() {
    auto paths = mrac::service::resolve_paths(options);
    (void)paths;
    return mrac::service::make_participant(options, name);
  }();
  if (!participant) {
    std::fprintf(stderr, "security_rogue: %s\n", participant.error().message.c_str());
    return 1;
  }
  // Discovery is counted from here on (SPDP of secured participants is not protected: a
  // stranger may see them announce themselves, but never their endpoints).
  (void)participants;
  const auto loop = mdds::loop_qos(10ms);
  std::atomic<std::uint64_t> seq{0};
  std::atomic<std::uint64_t> states{0};
  mdds::SubscriberCallbacks<msg::JointState> on_state;
  on_state.on_sample = [&](const msg::JointState& s, const mdds::SampleMeta&) {
    states.fetch_add(1);
    std::uint64_t seen = seq.load();
    while (s.seq() > seen && !seq.compare_exchange_weak(seen, s.seq())) {
    }
  };
  auto state_qos = loop;
  if (state_partition_joint > 0) {
    state_qos.partition = mdds::joint_partition(state_partition_joint);
  }
  auto state_sub = mdds::Subscriber<msg::JointState>::create(**participant, state_qos, on_state);
  auto command_qos = loop;
  command_qos.partition = mdds::joint_partition(partition_joint);
  command_qos.ownership_strength = mdds::kPrimaryStrength + 1;  // outranks the controller
  auto command_pub = mdds::Publisher<msg::JointCommand>::create(**participant, command_qos);
  if (!state_sub || !command_pub) {
    std::fprintf(stderr, "security_rogue: cannot create the DDS entities: the %s: %s\n",
                 !state_sub ? "JointState reader" : "JointCommand writer",
                 (!state_sub ? state_sub.error() : command_pub.error()).message.c_str());
    return 1;
  }
  const auto start = std::chrono::steady_clock::now();
  const auto end = start + std::chrono::milliseconds(static_cast<std::int64_t>(duration_s * 1000));
  bool moved = repartition_joint == 0;
  std::uint64_t written = 0;
  std::uint64_t last = 0;
  std::int32_t matched = 0;  // the most readers matched at any time
  auto next_blind = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() < end && !mrac::service::stop_requested()) {
    if (!moved && std::chrono::steady_clock::now() - start >= 500ms) {
      moved = true;
      joint_id = repartition_joint;
      auto entity = (*participant)->publisher(command_qos.partition);
      eprosima::fastdds::dds::PublisherQos qos;
      if (!entity ||
          (*entity)->get_qos(qos) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
        std::fprintf(stderr, "security_rogue: no publisher to move\n");
        return 1;
      }
      // The partitions libs/dds gives a writer in partition jointM (user_data_locator.cpp).
      const std::string to = mdds::joint_partition(repartition_joint);
      qos.partition().clear();
      for (const std::string& p : {std::string(), to, std::string("mrac.shm"), "mrac.shm." + to}) {
        qos.partition().push_back(p.c_str());
      }
      const auto set = (*entity)->set_qos(qos);
      std::printf("ROGUE moved to %s: set_qos %s\n", to.c_str(),
                  set == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK ? "ok" : "refused");
    }
    matched = std::max(matched, (*command_pub)->matched());
    const std::uint64_t now_seq = seq.load();
    const bool new_cycle = now_seq != last;
    const bool blind = now_seq == 0 && std::chrono::steady_clock::now() >= next_blind;
    if (!new_cycle && !blind) {
      std::this_thread::sleep_for(1ms);
      continue;
    }
    last = now_seq;
    next_blind = std::chrono::steady_clock::now() + 10ms;
    msg::JointCommand c;
    c.joint_id(static_cast<std::uint32_t>(joint_id));
    c.seq(now_seq);
    c.voltage_v(voltage_v);
    c.state_received_ns(mrac::realtime_ns());
    c.stamp_ns(mrac::realtime_ns());
    (*command_pub)->write(c);
    ++written;
  }
  // Participants: SPDP announcements are never protected, so a stranger may see the secured
  // participants announce themselves; their endpoints and samples it never gets.
  std::printf("ROGUE participants=%d states=%llu matched=%d written=%llu\n",
              (*participant)->known_peers().alive(), static_cast<unsigned long long>(states.load()),
              static_cast<int>(matched), static_cast<unsigned long long>(written));
  return 0;
}
