#include "recorder.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <string>
#include <system_error>
#include <thread>

#include "mrac/service/signals.hpp"

namespace mrac::recorder {
namespace {

constexpr auto kStopPoll = std::chrono::milliseconds(20);

// Loop and status topics: kRecord keeps a burst; SafetyState: kState, so the latched verdict
// is recorded on joining; commands: kCommand (reliable, never replayed).
template <class T>
dds::QosPreset preset_for() {
  if constexpr (std::is_same_v<T, msg::SafetyState>) {
    return dds::QosPreset::kState;
  } else if constexpr (std::is_same_v<T, msg::MotionRequest> ||
                       std::is_same_v<T, msg::SafetyCommand>) {
    return dds::QosPreset::kCommand;
  } else {
    return dds::QosPreset::kRecord;
  }
}

}  // namespace

Result<std::unique_ptr<Recorder>> Recorder::create(dds::Participant& participant,
                                                   const RecorderOptions& options) {
  std::error_code ec;
  std::filesystem::create_directories(options.out_dir, ec);
  if (ec) {
    return fail("--out: cannot create '" + options.out_dir.string() + "': " + ec.message());
  }
  std::unique_ptr<Recorder> self(new Recorder(options));
  Result<void> created;
  std::apply(
      [&](auto&... topic) {
        const auto make = [&](auto& slot) {
          using Topic = typename std::decay_t<decltype(slot)>::element_type;
          if (!created) {
            return;
          }
          dds::TopicQos qos;
          qos.preset = preset_for<typename Topic::Sample>();
          auto made = Topic::create(participant, qos, options.out_dir, options.queue_limit);
          if (!made) {
            created = std::unexpected(made.error());
            return;
          }
          slot = std::move(*made);
        };
        (make(topic), ...);
      },
      self->topics_);
  if (!created) {
    return std::unexpected(created.error());
  }
  return self;
}

bool Recorder::flush_all() {
  bool ok = true;
  std::apply(
      [&](auto&... topic) {
        const auto flush_one = [&](auto& t) {
          if (auto written = t->flush(); !written) {
            if (!write_failed_) {
              spdlog::error("{}", written.error().message);
            }
            ok = false;
          }
        };
        (flush_one(topic), ...);
      },
      topics_);
  write_failed_ = write_failed_ || !ok;
  return ok;
}

int Recorder::run() {
  spdlog::info("recording every topic to {} (flush every {} s)", options_.out_dir.string(),
               options_.flush_interval_s);
  const auto interval = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(options_.flush_interval_s));
  auto next_flush = std::chrono::steady_clock::now() + interval;
  while (!service::stop_requested()) {
    std::this_thread::sleep_for(kStopPoll);
    const auto now = std::chrono::steady_clock::now();
    if (now >= next_flush) {
      flush_all();
      next_flush = std::max(next_flush + interval, now);
    }
  }
  std::apply([](auto&... topic) { (topic->stop_reading(), ...); }, topics_);
  flush_all();

  std::string counts;
  std::uint64_t dropped = 0;
  std::apply(
      [&](auto&... topic) {
        const auto add = [&](auto& t) {
          counts += (counts.empty() ? "" : ", ") + std::to_string(t->recorded()) + " " +
                    std::filesystem::path(t->path()).stem().string();
          dropped += t->dropped();
        };
        (add(topic), ...);
      },
      topics_);
  spdlog::info("recorded {}; dropped {} (queue overflow)", counts, dropped);
  if (dropped > 0) {
    spdlog::error(
        "{} samples were dropped: the writer fell behind the queue limit of {} per "
        "topic",
        dropped, options_.queue_limit);
  }
  return dropped > 0 || write_failed_ ? 1 : 0;
}

}  // namespace mrac::recorder
