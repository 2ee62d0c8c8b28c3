// Test publisher of bad DDS data into a running system (docs/safety.md): it follows the gateway's
// cycle (JointState) and the planner's setpoints, and writes one kind of bad sample for one joint
// each cycle for --duration-s seconds.
//   fault_pub --case setpoint_nan|setpoint_inf|setpoint_huge|setpoint_out_of_limit|
//                    setpoint_wrong_joint|setpoint_stale|setpoint_future|setpoint_duplicate|
//                    setpoint_backwards|command_not_owner|command_nan|state_wrong_joint|
//                    state_stale|state_future|safety_running|safety_fault
//             --joint J --duration-s S --domain D [--name N] [--voltage V]
// --name is the participant name (default fault_pub): "mrac-joint-2" claims to be joint 2's
// controller, "mrac-supervisor" the supervisor. --voltage is the command_* voltage.
// Exit code 0 after publishing, 1 when the system was not found, 2 for bad arguments.
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>

#include "mrac/common/clock.hpp"
#include "mrac/dds/publisher.hpp"
#include "mrac/dds/subscriber.hpp"
#include "mrac/service/cli_checks.hpp"
#include "mrac/service/dds_setup.hpp"
#include "mrac/service/signals.hpp"

namespace {

using namespace std::chrono_literals;
namespace msg = mrac::msg;
namespace mdds = mrac::dds;

const std::set<std::string> kCases = {
    "setpoint_nan",         "setpoint_inf",      "setpoint_huge",   "setpoint_out_of_limit",
    "setpoint_wrong_joint", "setpoint_stale",    "setpoint_future", "setpoint_duplicate",
    "setpoint_backwards",   "command_not_owner", "command_nan",     "state_wrong_joint",
    "state_stale",          "state_future",      "safety_running",  "safety_fault"};

struct Latest {
  std::mutex mutex;
  std::uint64_t state_seq = 0;
  std::uint64_t gateway_writer = 0;
  msg::JointState state;
  msg::JointSetpoint setpoint;
  bool have_setpoint = false;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bad DDS data for one joint"};
  mrac::service::CommonOptions common;
  mrac::service::add_common_options(app, common);
  std::string fault_case;
  int joint = 2;
  double duration_s = 1.0;
  std::string name = "fault_pub";
  double voltage_v = 4.9;
  app.add_option("--case", fault_case)->required()->check(CLI::IsMember(kCases));
  app.add_option("--name", name, "Participant name");
  app.add_option("--voltage", voltage_v, "command_*: the voltage, V")
      ->check(mrac::service::finite_range(-5.0, 5.0));
  app.add_option("--joint", joint)->check(CLI::Range(1, 4));
  app.add_option("--duration-s", duration_s)->check(mrac::service::finite_range(0.1, 60.0));
  if (const int code = mrac::service::parse_cli(app, argc, argv); code >= 0) {
    return code;
  }
  mrac::service::install_stop_handlers();
  auto participant = mrac::service::make_participant(common, name);
  if (!participant) {
    std::fprintf(stderr, "fault_pub: %s\n", participant.error().message.c_str());
    return 1;
  }
  const auto period = std::chrono::nanoseconds(10'000'000);
  const auto loop = mdds::loop_qos(period);
  auto latest = std::make_shared<Latest>();
  const auto id = static_cast<std::uint32_t>(joint);
  mdds::SubscriberCallbacks<msg::JointState> on_state;
  on_state.on_sample = [latest, id](const msg::JointState& s, const mdds::SampleMeta& meta) {
    if (s.joint_id() != id) {
      return;
    }
    std::lock_guard lock(latest->mutex);
    if (latest->gateway_writer == 0) {
      latest->gateway_writer = meta.writer_id;  // before we write any JointState ourselves
    }
    if (meta.writer_id == latest->gateway_writer) {
      latest->state_seq = std::max(latest->state_seq, s.seq());
      latest->state = s;
    }
  };
  mdds::SubscriberCallbacks<msg::JointSetpoint> on_setpoint;
  on_setpoint.on_sample = [latest, id](const msg::JointSetpoint& s, const mdds::SampleMeta&) {
    if (s.joint_id() == id) {
      std::lock_guard lock(latest->mutex);
      latest->setpoint = s;
      latest->have_setpoint = true;
    }
  };
  auto state_sub = mdds::Subscriber<msg::JointState>::create(**participant, loop, on_state);
  auto setpoint_sub =
      mdds::Subscriber<msg::JointSetpoint>::create(**participant, mdds::watch_qos(), on_setpoint);
  // Into the joint's partition, where its controller reads (TopicQos::partition).
  auto joint_loop = loop;
  joint_loop.partition = mdds::joint_partition(joint);
  auto setpoint_pub = mdds::Publisher<msg::JointSetpoint>::create(**participant, joint_loop);
  // JointCommand has EXCLUSIVE ownership: the worst stranger outranks the joint's controller,
  // or DDS would never deliver its samples at all.
  auto command_qos = joint_loop;  // the gateway reads joint N's commands in partition jointN
  command_qos.ownership_strength = mdds::kPrimaryStrength + 1;
  auto command_pub = mdds::Publisher<msg::JointCommand>::create(**participant, command_qos);
  auto state_pub = mdds::Publisher<msg::JointState>::create(**participant, joint_loop);
  auto safety_pub = mdds::Publisher<msg::SafetyState>::create(
      **participant, {mdds::QosPreset::kState, {}, {}, {}});
  if (!state_sub || !setpoint_sub || !setpoint_pub || !command_pub || !state_pub || !safety_pub) {
    std::fprintf(stderr, "fault_pub: cannot create the DDS entities\n");
    return 1;
  }
  const auto found_by = std::chrono::steady_clock::now() + 10s;
  for (;;) {
    {
      std::lock_guard lock(latest->mutex);
      if (latest->state_seq > 0 && latest->have_setpoint) {
        break;
      }
    }
    if (std::chrono::steady_clock::now() > found_by) {
      std::fprintf(stderr, "fault_pub: no JointState and JointSetpoint of joint %d in 10 s\n",
                   joint);
      return 1;
    }
    std::this_thread::sleep_for(10ms);
  }
  std::this_thread::sleep_for(300ms);  // let the readers match our writers too (best effort)

  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const auto end = std::chrono::steady_clock::now() +
                   std::chrono::milliseconds(static_cast<std::int64_t>(duration_s * 1000));
  std::uint64_t writer_seq = 0;
  std::uint64_t written = 0;
  std::uint64_t last_seq = 0;
  while (std::chrono::steady_clock::now() < end && !mrac::service::stop_requested()) {
    std::uint64_t seq = 0;
    msg::JointSetpoint sp;
    {
      std::lock_guard lock(latest->mutex);
      seq = latest->state_seq;
      sp = latest->setpoint;
    }
    if (seq == last_seq) {
      std::this_thread::sleep_for(1ms);
      continue;
    }
    last_seq = seq;
    const std::int64_t now = mrac::realtime_ns();
    sp.seq(seq + 1);
    sp.stamp_ns(now);
    sp.writer_seq(++writer_seq);
    if (fault_case.rfind("setpoint_", 0) == 0) {
      if (fault_case == "setpoint_nan") {
        sp.position_rad(nan);
      } else if (fault_case == "setpoint_inf") {
        sp.velocity_rad_s(inf);
      } else if (fault_case == "setpoint_huge") {
        sp.position_rad(1e9);
      } else if (fault_case == "setpoint_out_of_limit") {
        sp.position_rad(3.5);  // 200 deg: outside every joint's limits
      } else if (fault_case == "setpoint_wrong_joint") {
        sp.joint_id(7);
      } else if (fault_case == "setpoint_stale") {
        sp.stamp_ns(now - 10'000'000'000);
      } else if (fault_case == "setpoint_future") {
        sp.stamp_ns(now + 10'000'000'000);
      }
      if (fault_case == "setpoint_duplicate" || fault_case == "setpoint_backwards") {
        // A copy of the planner's own setpoint (harmless when accepted as a new writer's
        // first sample), then the same seq again, or an older one.
        sp.seq(seq);
        (*setpoint_pub)->write(sp);
        sp.seq(fault_case == "setpoint_duplicate" ? seq : seq - 3);
      }
      (*setpoint_pub)->write(sp);
    } else if (fault_case.rfind("command_", 0) == 0) {
      msg::JointCommand c;
      c.joint_id(id);
      c.seq(seq);
      c.stamp_ns(now);
      c.state_received_ns(now);
      c.writer_seq(writer_seq);
      c.law_id(2);
      c.voltage_v(fault_case == "command_nan" ? nan : voltage_v);
      (*command_pub)->write(c);
    } else if (fault_case.rfind("safety_", 0) == 0) {
      msg::SafetyState v;
      v.counter(1'000'000 + writer_seq);
      v.stamp_ns(now);
      v.state(fault_case == "safety_running" ? 2 : 5);
      v.stop_category(fault_case == "safety_running" ? 255 : 1);
      v.reason_text("spoofed");
      (*safety_pub)->write(v);
    } else {
      // A copy of the gateway's latest sample with one bad field.
      msg::JointState s;
      {
        std::lock_guard lock(latest->mutex);
        s = latest->state;
      }
      if (fault_case == "state_wrong_joint") {
        s.joint_id(9);
      }
      s.stamp_ns(fault_case == "state_stale"    ? now - 10'000'000'000
                 : fault_case == "state_future" ? now + 10'000'000'000
                                                : now);
      (*state_pub)->write(s);
    }
    ++written;
  }
  std::printf("fault_pub: %s on joint %d: %llu cycles written\n", fault_case.c_str(), joint,
              static_cast<unsigned long long>(written));
  return 0;
}
