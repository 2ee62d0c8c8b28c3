// Test peer: publishes or subscribes JointState through the project's DDS profile.
//   dds_peer --role pub --count 500 --rate-hz 100 --deadline-ms 30 --domain N
//   dds_peer --role sub --count 500 --deadline-ms 30 --timeout-s 30 --domain N
// The subscriber exits 0 only if every sample arrived, in order, with no deadline missed.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>

#include "mrac/common/clock.hpp"
#include "mrac/dds/publisher.hpp"
#include "mrac/dds/subscriber.hpp"
#include "mrac/service/cli_checks.hpp"
#include "mrac/service/dds_setup.hpp"

namespace {

using namespace std::chrono_literals;
using mrac::msg::JointState;

int run_pub(mrac::dds::Participant& participant, const mrac::dds::TopicQos& qos, int count,
            double rate_hz) {
  auto pub = mrac::dds::Publisher<JointState>::create(participant, qos);
  if (!pub) {
    std::fprintf(stderr, "dds_peer: %s\n", pub.error().message.c_str());
    return 1;
  }
  const auto start = std::chrono::steady_clock::now();
  while ((*pub)->matched() < 1) {
    if (std::chrono::steady_clock::now() - start > 20s) {
      std::fprintf(stderr, "dds_peer: no subscriber matched within 20 s\n");
      return 1;
    }
    std::this_thread::sleep_for(10ms);
  }
  std::this_thread::sleep_for(500ms);  // let the reader match us too (best effort)
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / rate_hz));
  auto next = std::chrono::steady_clock::now();
  JointState sample;
  sample.joint_id(1);
  for (int i = 1; i <= count; ++i) {
    sample.seq(static_cast<std::uint64_t>(i));
    sample.stamp_ns(mrac::realtime_ns());
    sample.position_rad(0.001 * i);
    (*pub)->write(sample);
    next += period;
    std::this_thread::sleep_until(next);
  }
  std::this_thread::sleep_for(300ms);
  std::printf("published %d\n", count);
  return 0;
}

int run_sub(mrac::dds::Participant& participant, const mrac::dds::TopicQos& qos, int count,
            double timeout_s) {
  std::atomic<int> received{0};
  std::atomic<int> out_of_order{0};
  std::atomic<std::uint64_t> last_seq{0};
  std::atomic<std::int64_t> deadline_misses_in_stream{0};
  mrac::dds::SubscriberCallbacks<JointState> callbacks;
  callbacks.on_sample = [&](const JointState& s, const mrac::dds::SampleMeta&) {
    if (s.seq() != last_seq.load() + 1) {
      out_of_order.fetch_add(1);
    }
    last_seq.store(s.seq());
    received.fetch_add(1);
  };
  callbacks.on_deadline_missed = [&] {
    if (received.load() > 0 && received.load() < count) {
      deadline_misses_in_stream.fetch_add(1);
    }
  };
  auto sub = mrac::dds::Subscriber<JointState>::create(participant, qos, callbacks);
  if (!sub) {
    std::fprintf(stderr, "dds_peer: %s\n", sub.error().message.c_str());
    return 1;
  }
  const auto start = std::chrono::steady_clock::now();
  while (received.load() < count &&
         std::chrono::steady_clock::now() - start < std::chrono::duration<double>(timeout_s)) {
    std::this_thread::sleep_for(5ms);
  }
  const auto stats = (*sub)->stats();
  std::printf("received %d of %d, out_of_order %d, last_seq %llu, deadline_missed_in_stream %lld,"
              " deadline_missed_raw %llu\n",
              received.load(), count, out_of_order.load(),
              static_cast<unsigned long long>(last_seq.load()),
              static_cast<long long>(deadline_misses_in_stream.load()),
              static_cast<unsigned long long>(stats.deadline_missed_raw));
  const bool ok = received.load() == count && out_of_order.load() == 0 &&
                  deadline_misses_in_stream.load() == 0;
  return ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"JointState test peer"};
  mrac::service::CommonOptions common;
  mrac::service::add_common_options(app, common);
  std::string role;
  int count = 500;
  double rate_hz = 100.0;
  int deadline_ms = 30;
  double timeout_s = 30.0;
  app.add_option("--role", role, "pub or sub")->required()->check(CLI::IsMember({"pub", "sub"}));
  app.add_option("--count", count)->check(CLI::Range(1, 1000000));
  app.add_option("--rate-hz", rate_hz)->check(mrac::service::finite_range(1.0, 10000.0));
  app.add_option("--deadline-ms", deadline_ms)->check(CLI::Range(1, 100000));
  app.add_option("--timeout-s", timeout_s)->check(mrac::service::finite_range(1.0, 600.0));
  if (const int code = mrac::service::parse_cli(app, argc, argv); code >= 0) {
    return code;
  }
  auto participant = mrac::service::make_participant(common, "dds_peer_" + role);
  if (!participant) {
    std::fprintf(stderr, "dds_peer: %s\n", participant.error().message.c_str());
    return 1;
  }
  mrac::dds::TopicQos qos;
  qos.preset = mrac::dds::QosPreset::kLoop;
  qos.deadline = std::chrono::milliseconds(deadline_ms);
  qos.liveliness_lease = std::chrono::milliseconds(5 * deadline_ms);
  return role == "pub" ? run_pub(**participant, qos, count, rate_hz)
                       : run_sub(**participant, qos, count, timeout_s);
}
