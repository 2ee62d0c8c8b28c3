// mrac-watch-probe: what a watcher's way of reading costs in wake-ups (docs/performance.md).
// Joins a running system (--domain, the project's profile), reads every JointState,
// JointCommand and JointSetpoint (record preset: best effort, 64 deep; default partition, so
// every writer's samples) and, after --warmup-s, counts for --duration-s: the samples read and
// the context switches of each of its threads (/proc/self/task/*/status). --mode listener: a
// listener per reader, called by Fast DDS's receive thread per burst (as mrac-record and
// mrac-monitor read). --mode poll: dds::PolledReader, nobody called per sample; the main
// thread takes everything every --poll-ms.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "mrac/dds/polled_reader.hpp"
#include "mrac/dds/subscriber.hpp"
#include "mrac/service/cli_checks.hpp"
#include "mrac/service/dds_setup.hpp"

namespace {

using Clock = std::chrono::steady_clock;

struct ThreadSwitches {
  std::string name;
  long long switches = 0;  // voluntary + nonvoluntary
};

std::map<int, ThreadSwitches> thread_switches() {
  std::map<int, ThreadSwitches> out;
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task")) {
    std::ifstream status(task.path() / "status");
    ThreadSwitches t;
    for (std::string line; std::getline(status, line);) {
      if (line.rfind("Name:", 0) == 0) {
        t.name = line.substr(line.find_first_not_of(" \t", 5));
      } else if (line.find("ctxt_switches:") != std::string::npos) {
        t.switches += std::stoll(line.substr(line.find(':') + 1));
      }
    }
    out[std::stoi(task.path().filename().string())] = t;
  }
  return out;
}

template <class T>
auto listen(mrac::dds::Participant& participant, const mrac::dds::TopicQos& qos,
            std::atomic<long long>& count) {
  mrac::dds::SubscriberCallbacks<T> callbacks;
  callbacks.on_sample = [&count](const T&, const mrac::dds::SampleMeta&) { count.fetch_add(1); };
  return mrac::dds::Subscriber<T>::create(participant, qos, std::move(callbacks));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"mrac-watch-probe: a watcher's wake-ups, listener or polled"};
  mrac::service::CommonOptions common;
  mrac::service::add_common_options(app, common);
  std::string mode = "listener";
  double poll_ms = 250.0;
  double warmup_s = 3.0;
  double duration_s = 20.0;
  double rate_hz = 100.0;
  app.add_option("--mode", mode, "listener or poll")->check(CLI::IsMember({"listener", "poll"}));
  app.add_option("--poll-ms", poll_ms, "poll: take everything this often")
      ->check(mrac::service::finite_range(1.0, 10000.0));
  app.add_option("--warmup-s", warmup_s)->check(mrac::service::finite_range(0.0, 600.0));
  app.add_option("--duration-s", duration_s)->check(mrac::service::finite_range(1.0, 3600.0));
  app.add_option("--rate", rate_hz, "the system's cycle rate, for per-cycle numbers")
      ->check(mrac::service::finite_range(1.0, 10000.0));
  if (const int code = mrac::service::parse_cli(app, argc, argv); code >= 0) {
    return code;
  }
  auto participant = mrac::service::make_participant(common, "mrac-watch-probe");
  if (!participant) {
    std::fprintf(stderr, "mrac-watch-probe: %s\n", participant.error().message.c_str());
    return 1;
  }
  mrac::dds::TopicQos qos;
  qos.preset = mrac::dds::QosPreset::kRecord;
  std::atomic<long long> samples{0};
  const bool poll = mode == "poll";
  std::unique_ptr<mrac::dds::Subscriber<mrac::msg::JointState>> state_sub;
  std::unique_ptr<mrac::dds::Subscriber<mrac::msg::JointCommand>> command_sub;
  std::unique_ptr<mrac::dds::Subscriber<mrac::msg::JointSetpoint>> setpoint_sub;
  std::unique_ptr<mrac::dds::PolledReader<mrac::msg::JointState>> state_poll;
  std::unique_ptr<mrac::dds::PolledReader<mrac::msg::JointCommand>> command_poll;
  std::unique_ptr<mrac::dds::PolledReader<mrac::msg::JointSetpoint>> setpoint_poll;
  bool ok = true;
  const auto keep = [&ok](auto made, auto& slot) {
    if (!made) {
      std::fprintf(stderr, "mrac-watch-probe: %s\n", made.error().message.c_str());
      ok = false;
      return;
    }
    slot = std::move(*made);
  };
  if (poll) {
    keep(mrac::dds::PolledReader<mrac::msg::JointState>::create(**participant, qos), state_poll);
    keep(mrac::dds::PolledReader<mrac::msg::JointCommand>::create(**participant, qos),
         command_poll);
    keep(mrac::dds::PolledReader<mrac::msg::JointSetpoint>::create(**participant, qos),
         setpoint_poll);
  } else {
    keep(listen<mrac::msg::JointState>(**participant, qos, samples), state_sub);
    keep(listen<mrac::msg::JointCommand>(**participant, qos, samples), command_sub);
    keep(listen<mrac::msg::JointSetpoint>(**participant, qos, samples), setpoint_sub);
  }
  if (!ok) {
    return 1;
  }
  const auto count = [&samples](const auto&) { samples.fetch_add(1); };
  const auto period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double, std::milli>(poll_ms));
  const auto run_until = [&](Clock::time_point end) {
    auto next = Clock::now();
    while (Clock::now() < end) {
      if (poll) {
        state_poll->take_all(count);
        command_poll->take_all(count);
        setpoint_poll->take_all(count);
        next += period;
      } else {
        next = end;
      }
      std::this_thread::sleep_until(std::min(next, end));
    }
  };
  run_until(Clock::now() +
            std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(warmup_s)));
  const auto before = thread_switches();
  const long long samples_before = samples.load();
  const auto start = Clock::now();
  run_until(start +
            std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(duration_s)));
  const double elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
  const auto after = thread_switches();
  const double cycles = elapsed_s * rate_hz;
  std::vector<std::pair<double, std::string>> threads;
  double total = 0.0;
  for (const auto& [tid, t] : after) {
    const auto it = before.find(tid);
    const long long n = t.switches - (it == before.end() ? 0 : it->second.switches);
    total += static_cast<double>(n);
    threads.emplace_back(static_cast<double>(n) / cycles, t.name + "/" + std::to_string(tid));
  }
  std::sort(threads.rbegin(), threads.rend());
  char every[48] = "";
  if (poll) {
    std::snprintf(every, sizeof every, " every %.0f ms", poll_ms);
  }
  std::printf("mode %s%s: %.1f s, %.2f samples per cycle, %.2f wake-ups per cycle (%.0f/s)\n",
              mode.c_str(), every, elapsed_s,
              static_cast<double>(samples.load() - samples_before) / cycles, total / cycles,
              total / elapsed_s);
  for (const auto& [per_cycle, name] : threads) {
    if (per_cycle >= 0.005) {
      std::printf("  thread %s: %.2f per cycle\n", name.c_str(), per_cycle);
    }
  }
  return 0;
}
