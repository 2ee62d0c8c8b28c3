// Test publisher of any topic, numbered 1..count (seq, counter or request_id = i).
//   tools_topic_pub --topics all|JointState,SafetyState,... --count N --rate-hz R
//                   [--state S] [--position-deg X] [--reason TEXT] --domain D
// With --count 0 it publishes until SIGTERM without waiting for subscribers; otherwise it
// waits for every writer to match, publishes, and waits for reliable acknowledgments.
#include <chrono>
#include <cstdio>
#include <memory>
#include <set>
#include <string>
#include <thread>

#include "mrac/common/clock.hpp"
#include "mrac/common/units.hpp"
#include "mrac/dds/publisher.hpp"
#include "mrac/service/cli_checks.hpp"
#include "mrac/service/dds_setup.hpp"
#include "mrac/service/signals.hpp"

namespace {

using namespace std::chrono_literals;
namespace msg = mrac::msg;

struct Options {
  int state = 2;
  double position_deg = 0.0;
  std::string reason = "test, \"quoted\"";
};

void fill(msg::JointState& s, std::uint64_t i, const Options& o) {
  s.joint_id(1);
  s.seq(i);
  s.stamp_ns(mrac::realtime_ns());
  s.sync_stamp_ns(s.stamp_ns() - 100'000);
  s.position_rad(mrac::rad_from_deg(o.position_deg));
  s.drive_state(4);
}
void fill(msg::JointCommand& s, std::uint64_t i, const Options&) {
  s.joint_id(1);
  s.seq(i);
  s.stamp_ns(mrac::realtime_ns());
  s.writer_seq(i);
  s.voltage_v(0.5);
  s.law_id(2);
}
void fill(msg::JointSetpoint& s, std::uint64_t i, const Options& o) {
  s.joint_id(1);
  s.seq(i);
  s.stamp_ns(mrac::realtime_ns());
  s.writer_seq(i);
  s.position_rad(mrac::rad_from_deg(o.position_deg));
}
void fill(msg::ControllerStatus& s, std::uint64_t i, const Options&) {
  s.joint_id(1);
  s.seq(i);
  s.stamp_ns(mrac::realtime_ns());
  s.writer_seq(i);
  s.k1(0.25);
}
void fill(msg::SafetyState& s, std::uint64_t i, const Options& o) {
  s.counter(i);
  s.stamp_ns(mrac::realtime_ns());
  s.state(static_cast<std::uint8_t>(o.state));
  s.stop_category(255);
  s.reason_text(o.reason);
}
void fill(msg::MotionRequest& s, std::uint64_t i, const Options&) {
  s.request_id(i);
  s.stamp_ns(mrac::realtime_ns());
  s.kind(2);
  s.goal_position_rad({0.1, 0.2, 0.3, 0.4});
}
void fill(msg::SafetyCommand& s, std::uint64_t i, const Options&) {
  s.request_id(i);
  s.stamp_ns(mrac::realtime_ns());
  s.command(0);
  s.stop_category(1);
  s.source("tools_topic_pub");
}
void fill(msg::GatewayStatus& s, std::uint64_t i, const Options&) {
  s.seq(i);
  s.stamp_ns(mrac::realtime_ns());
  s.writer_seq(i);
  s.drives()[3].statusword(0x0237);
}

template <class T>
mrac::dds::QosPreset writer_preset() {
  if constexpr (std::is_same_v<T, msg::SafetyState>) {
    return mrac::dds::QosPreset::kState;
  } else if constexpr (std::is_same_v<T, msg::MotionRequest> ||
                       std::is_same_v<T, msg::SafetyCommand>) {
    return mrac::dds::QosPreset::kCommand;
  } else if constexpr (std::is_same_v<T, msg::ControllerStatus> ||
                       std::is_same_v<T, msg::GatewayStatus>) {
    return mrac::dds::QosPreset::kStatus;
  } else {
    return mrac::dds::QosPreset::kLoop;
  }
}

template <class T>
struct Channel {
  std::unique_ptr<mrac::dds::Publisher<T>> publisher;
  T sample;

  bool open(mrac::dds::Participant& participant, const std::set<std::string>& topics,
            std::chrono::nanoseconds period) {
    const std::string name = mrac::dds::TopicTraits<T>::kName;
    if (!topics.contains("all") && !topics.contains(name)) {
      return true;
    }
    mrac::dds::TopicQos qos;
    qos.preset = writer_preset<T>();
    if (qos.preset == mrac::dds::QosPreset::kLoop) {
      qos = mrac::dds::loop_qos(period);
    }
    auto made = mrac::dds::Publisher<T>::create(participant, qos);
    if (!made) {
      std::fprintf(stderr, "tools_topic_pub: %s\n", made.error().message.c_str());
      return false;
    }
    publisher = std::move(*made);
    return true;
  }
  bool matched() const { return !publisher || publisher->matched() > 0; }
  void write(std::uint64_t i, const Options& options) {
    if (publisher) {
      fill(sample, i, options);
      publisher->write(sample);
    }
  }
  void wait_acknowledged() {
    if (publisher && writer_preset<T>() != mrac::dds::QosPreset::kLoop &&
        writer_preset<T>() != mrac::dds::QosPreset::kStatus) {
      publisher->wait_for_acknowledgments(3s);
    }
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"test publisher"};
  mrac::service::CommonOptions common;
  mrac::service::add_common_options(app, common);
  std::string topic_list = "all";
  int count = 100;
  double rate_hz = 100.0;
  Options options;
  app.add_option("--topics", topic_list);
  app.add_option("--count", count)->check(CLI::Range(0, 1000000));
  app.add_option("--rate-hz", rate_hz)->check(mrac::service::finite_range(1.0, 10000.0));
  app.add_option("--state", options.state)->check(CLI::Range(0, 255));
  app.add_option("--position-deg", options.position_deg)->check(mrac::service::finite());
  app.add_option("--reason", options.reason, "SafetyState.reason_text (at most 95 characters)");
  if (const int code = mrac::service::parse_cli(app, argc, argv); code >= 0) {
    return code;
  }
  std::set<std::string> topics;
  for (std::size_t start = 0; start <= topic_list.size();) {
    const std::size_t comma = std::min(topic_list.find(',', start), topic_list.size());
    topics.insert(topic_list.substr(start, comma - start));
    start = comma + 1;
  }
  mrac::service::install_stop_handlers();
  auto participant = mrac::service::make_participant(common, "tools_topic_pub");
  if (!participant) {
    std::fprintf(stderr, "tools_topic_pub: %s\n", participant.error().message.c_str());
    return 1;
  }
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / rate_hz));
  std::tuple<Channel<msg::JointState>, Channel<msg::JointCommand>, Channel<msg::JointSetpoint>,
             Channel<msg::ControllerStatus>, Channel<msg::SafetyState>, Channel<msg::MotionRequest>,
             Channel<msg::SafetyCommand>, Channel<msg::GatewayStatus>>
      channels;
  const bool opened = std::apply(
      [&](auto&... c) { return (c.open(**participant, topics, period) && ...); }, channels);
  if (!opened) {
    return 1;
  }
  if (count > 0) {
    const auto deadline = std::chrono::steady_clock::now() + 20s;
    while (!std::apply([](auto&... c) { return (c.matched() && ...); }, channels)) {
      if (std::chrono::steady_clock::now() > deadline) {
        std::fprintf(stderr, "tools_topic_pub: not every writer matched within 20 s\n");
        return 1;
      }
      std::this_thread::sleep_for(10ms);
    }
    std::this_thread::sleep_for(500ms);  // let the readers match us too (best effort)
  }
  auto next = std::chrono::steady_clock::now();
  std::uint64_t written = 0;
  for (std::uint64_t i = 1;
       (count == 0 || i <= static_cast<std::uint64_t>(count)) && !mrac::service::stop_requested();
       ++i) {
    std::apply([&](auto&... c) { (c.write(i, options), ...); }, channels);
    written = i;
    next += period;
    std::this_thread::sleep_until(next);
  }
  std::apply([](auto&... c) { (c.wait_acknowledged(), ...); }, channels);
  std::this_thread::sleep_for(300ms);
  std::printf("published %llu of each topic\n", static_cast<unsigned long long>(written));
  return 0;
}
