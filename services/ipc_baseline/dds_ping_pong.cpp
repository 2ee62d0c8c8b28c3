#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <fastdds/dds/core/condition/StatusCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <thread>

#include "mrac/common/clock.hpp"
#include "mrac/dds/publisher.hpp"
#include "mrac/dds/subscriber.hpp"
#include "mrac/rt/periodic_clock.hpp"
#include "mrac/rt/wake_signal.hpp"
#include "mrac/service/dds_setup.hpp"
#include "mrac/service/signals.hpp"
#include "ping_pong.hpp"

namespace mrac::ipc {
namespace {

constexpr const char* kPingTopic = "BenchPing";
constexpr const char* kPongTopic = "BenchPong";
constexpr auto kMatchTimeout = std::chrono::seconds(10);

dds::TopicQos topic_qos(const PingPongConfig& config, bool loop_qos) {
  if (loop_qos) {
    return dds::loop_qos(std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / config.rate_hz)));
  }
  return {dds::QosPreset::kStatus, {}, {}, {}};
}

template <class T>
[[noreturn]] void echo_until_stopped(const PingPongConfig& config,
                                     const service::CommonOptions& common, bool loop_qos) {
  (void)pin_to(config.pong_cpu);
  service::install_stop_handlers();
  auto participant = service::make_participant(common, "mrac-ipc-pong");
  if (!participant) {
    _exit(1);
  }
  const auto qos = topic_qos(config, loop_qos);
  auto pong = dds::Publisher<T>::create(**participant, qos, kPongTopic);
  if (!pong) {
    _exit(1);
  }
  dds::Publisher<T>* writer = pong->get();
  dds::SubscriberCallbacks<T> on_ping;
  on_ping.on_sample = [writer](const T& s, const dds::SampleMeta&) { writer->write(s); };
  auto ping = dds::Subscriber<T>::create(**participant, qos, on_ping, {}, kPingTopic);
  if (!ping) {
    _exit(1);
  }
  while (!service::stop_requested()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ping->reset();
  pong->reset();
  participant->reset();
  _exit(0);
}

// The listener's alternative, for the probe: the ping thread itself waits on a WaitSet and
// takes the samples (Fast DDS used directly; the services use libs/dds listeners only).
template <class T>
struct WaitSetReader {
  void create(dds::Participant& participant, const dds::TopicQos& qos, const char* name) {
    auto topic = participant.topic(
        name, eprosima::fastdds::dds::TypeSupport(new typename dds::TopicTraits<T>::PubSubType()));
    auto reader_qos = participant.reader_qos(qos);
    if (!topic || !reader_qos) {
      return;
    }
    subscriber = participant.subscriber();
    reader = subscriber->create_datareader(*topic, *reader_qos);
    if (reader != nullptr) {
      reader->get_statuscondition().set_enabled_statuses(
          eprosima::fastdds::dds::StatusMask::data_available());
      waitset.attach_condition(reader->get_statuscondition());
    }
  }
  std::int32_t matched() const {
    eprosima::fastdds::dds::SubscriptionMatchedStatus status;
    reader->get_subscription_matched_status(status);
    return status.current_count;
  }
  // Waits up to `timeout_ns` for data; true once the echo of `seq` was taken.
  bool wait_for(std::uint64_t seq, std::int64_t timeout_ns) {
    eprosima::fastdds::dds::ConditionSeq active;
    waitset.wait(
        active, eprosima::fastrtps::Duration_t(0, static_cast<std::uint32_t>(std::min<std::int64_t>(
                                                      timeout_ns, 999'999'999))));
    bool back = false;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      back |= info.valid_data && sample.seq() == seq;
    }
    return back;
  }
  WaitSetReader() = default;
  WaitSetReader(const WaitSetReader&) = delete;
  WaitSetReader& operator=(const WaitSetReader&) = delete;
  ~WaitSetReader() { destroy(); }  // before the participant, which is declared earlier
  void destroy() {
    if (reader != nullptr) {
      waitset.detach_condition(reader->get_statuscondition());
      subscriber->delete_datareader(reader);
      reader = nullptr;
    }
  }
  using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;
  eprosima::fastdds::dds::Subscriber* subscriber = nullptr;
  eprosima::fastdds::dds::DataReader* reader = nullptr;
  eprosima::fastdds::dds::WaitSet waitset;
  T sample;
};

}  // namespace

template <class T>
Result<PingPongResult> run_dds_of(const PingPongConfig& config,
                                  const service::CommonOptions& common, bool loop_qos) {
  const pid_t child = fork();  // before any DDS thread exists
  if (child < 0) {
    return fail("fork failed");
  }
  if (child == 0) {
    echo_until_stopped<T>(config, common, loop_qos);
  }
  const auto stop_child = [child] {
    kill(child, SIGTERM);
    waitpid(child, nullptr, 0);
  };
  (void)pin_to(config.ping_cpu);
  auto participant = service::make_participant(common, "mrac-ipc-ping");
  if (!participant) {
    stop_child();
    return std::unexpected(participant.error());
  }
  const auto qos = topic_qos(config, loop_qos);
  auto ping = dds::Publisher<T>::create(**participant, qos, kPingTopic);
  std::atomic<std::uint64_t> echoed_seq{0};
  rt::WakeSignal echoed;
  dds::SubscriberCallbacks<T> on_pong;
  on_pong.on_sample = [&](const T& s, const dds::SampleMeta&) {
    echoed_seq.store(s.seq(), std::memory_order_release);
    echoed.notify();
  };
  std::unique_ptr<dds::Subscriber<T>> pong;
  WaitSetReader<T> waitset_pong;
  if (config.waitset) {
    waitset_pong.create(**participant, qos, kPongTopic);
  } else if (auto listener =
                 dds::Subscriber<T>::create(**participant, qos, on_pong, {}, kPongTopic)) {
    pong = std::move(*listener);
  }
  if (!ping || (!pong && waitset_pong.reader == nullptr)) {
    stop_child();
    return fail("cannot create the ping/pong endpoints");
  }
  const auto pong_matched = [&] {
    return config.waitset ? waitset_pong.matched() : pong->stats().matched;
  };
  const auto deadline = std::chrono::steady_clock::now() + kMatchTimeout;
  while (pong_matched() < 1 || (*ping)->matched() < 1) {
    if (std::chrono::steady_clock::now() > deadline) {
      stop_child();
      return fail("the pong process did not match within 10 s");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // let the child match us too

  PingPongResult result;
  result.rtt_ns.reserve(config.count);
  T sample;
  const auto period_ns = static_cast<std::int64_t>(1e9 / config.rate_hz);
  rt::PeriodicClock clock(period_ns, monotonic_ns());
  for (std::uint64_t i = 1; i <= config.warmup + config.count; ++i) {
    clock.wait_next();
    sample.seq(i);
    const std::int64_t t0 = monotonic_ns();
    (*ping)->write(sample);
    const std::int64_t give_up = t0 + config.timeout_ns;
    bool back = false;
    while (config.waitset) {
      const std::int64_t left = give_up - monotonic_ns();
      if (left <= 0 || (back = waitset_pong.wait_for(i, left))) {
        break;
      }
    }
    while (!config.waitset) {
      const std::uint32_t seen = echoed.count();
      if (echoed_seq.load(std::memory_order_acquire) == i) {
        back = true;
        break;
      }
      const std::int64_t left = give_up - monotonic_ns();
      if (left <= 0) {
        break;
      }
      echoed.wait_for(seen, left);
    }
    const std::int64_t rtt = monotonic_ns() - t0;
    if (i > config.warmup) {
      if (back) {
        result.rtt_ns.push_back(rtt);
      } else {
        ++result.lost;
      }
    }
  }
  pong.reset();
  waitset_pong.destroy();
  ping->reset();
  stop_child();
  return result;
}

Result<PingPongResult> run_dds(const PingPongConfig& config, const service::CommonOptions& common,
                               bool loop_qos) {
  if (config.unkeyed_probe) {
    return run_dds_of<msg::GatewayStatus>(config, common, loop_qos);
  }
  return run_dds_of<msg::JointState>(config, common, loop_qos);
}

}  // namespace mrac::ipc
