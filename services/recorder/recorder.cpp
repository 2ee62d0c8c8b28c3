#include "recorder.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <string>
#include <system_error>

#include "mrac/common/clock.hpp"
#include "mrac/service/signals.hpp"
#include "mrac/service/stop_wait.hpp"

namespace mrac::recorder {
namespace {

constexpr auto kStatusInterval = std::chrono::seconds(5);
constexpr std::size_t kMaxWriterLines = 24;

// Loop and status topics: kRecord keeps a burst; SafetyState: kRecordState, kState's latched
// verdict on joining with a burst-deep history; commands: kCommand (reliable, VOLATILE: it matches every writer,
// a foreign VOLATILE one too) plus a second reader, kRequest (TRANSIENT_LOCAL), which gets the
// request of an mrac-move writer that matched this recorder only after its write (with
// kCommand alone that request was lost, about 1 in 25); MotionResult: kResult (reliable, the
// latest results replayed on joining).
template <class T>
dds::QosPreset preset_for() {
  if constexpr (std::is_same_v<T, msg::SafetyState>) {
    return dds::QosPreset::kRecordState;
  } else if constexpr (std::is_same_v<T, msg::MotionRequest> ||
                       std::is_same_v<T, msg::SafetyCommand>) {
    return dds::QosPreset::kCommand;
  } else if constexpr (std::is_same_v<T, msg::MotionResult>) {
    return dds::QosPreset::kResult;
  } else {
    return dds::QosPreset::kRecord;
  }
}

std::uint64_t carried(const std::map<std::string, std::uint64_t>& counts,
                      const std::string& topic) {
  const auto it = counts.find(topic);
  return it == counts.end() ? 0 : it->second;
}

}  // namespace

Result<std::unique_ptr<Recorder>> Recorder::create(dds::Participant& participant,
                                                   const RecorderOptions& options) {
  std::error_code ec;
  std::filesystem::create_directories(options.out_dir, ec);
  if (ec) {
    return fail("--out: cannot create '" + options.out_dir.string() + "': " + ec.message());
  }
  std::unique_ptr<Recorder> self(new Recorder(options, participant.known_peers()));
  self->summary_path_ = (options.out_dir / "summary.json").string();
  self->parent_ = parent_identity();
  const auto previous = read_previous_run(self->summary_path_);
  const bool append =
      previous && self->parent_.start_ticks != 0 && previous->parent == self->parent_;
  if (append) {
    self->carried_ = *previous;
    self->starts_ = previous->starts + 1;
  }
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
          using Sample = typename Topic::Sample;
          constexpr bool kRequestTopic = std::is_same_v<Sample, msg::MotionRequest> ||
                                         std::is_same_v<Sample, msg::SafetyCommand>;
          dds::TopicQos request_qos;
          request_qos.preset = dds::QosPreset::kRequest;
          auto made = Topic::create(participant, qos, options.out_dir, options.queue_limit,
                                    append ? &self->carried_ : nullptr,
                                    kRequestTopic ? &request_qos : nullptr);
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
  if (append) {
    std::uint64_t rows = 0;
    std::apply(
        [&](const auto&... topic) {
          const auto check = [&](const auto& t) {
            rows += t->recorded();
            if (t->file().partial_bytes > 0) {
              spdlog::warn("{}: cut the partial last row ({} bytes) the previous run left",
                           t->path(), t->file().partial_bytes);
            }
            if (t->file().unreadable_rows > 0) {
              spdlog::warn("{}: {} rows kept but not readable for the gap count", t->path(),
                           t->file().unreadable_rows);
            }
          };
          (check(topic), ...);
        },
        self->topics_);
    spdlog::warn(
        "start {} of this recording (same parent process, PID {}): appending to the {} rows "
        "already recorded; the samples missed while no recorder ran are counted as gaps",
        self->starts_, self->parent_.pid, rows);
  }
  self->write_summary_file();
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

void Recorder::note_liveness() {
  std::apply([&](auto&... topic) { (topic->note_liveness(*peers_), ...); }, topics_);
}

RecordingSummary Recorder::summary() const {
  RecordingSummary s;
  s.parent = parent_;
  s.starts = starts_;
  s.complete = complete_;
  s.flush_interval_s = options_.flush_interval_s;
  const std::int64_t now_ns = stop_ns_.value_or(realtime_ns());
  std::apply(
      [&](const auto&... topic) {
        const auto add = [&](const auto& t) {
          TopicSummary ts = t->summary(now_ns);
          ts.dds_lost += carried(carried_.dds_lost, ts.topic);
          ts.queue_dropped += carried(carried_.queue_dropped, ts.topic);
          s.topics.push_back(std::move(ts));
        };
        (add(topic), ...);
      },
      topics_);
  return s;
}

void Recorder::write_summary_file() {
  if (auto ok = write_summary(summary_path_, summary()); !ok) {
    if (!summary_failed_) {
      spdlog::error("{}", ok.error().message);
    }
    summary_failed_ = true;
  }
}

std::string Recorder::counts_line(const RecordingSummary& s) const {
  std::uint64_t missing = 0;
  std::uint64_t gaps = 0;
  std::uint64_t dds_lost = 0;
  std::uint64_t dropped = 0;
  std::uint64_t silent = 0;
  std::uint64_t silent_missing = 0;
  std::string per_topic;
  std::string silent_topics;
  const TopicSummary* largest = nullptr;
  for (const auto& t : s.topics) {
    silent += t.silent_writers;
    silent_missing += t.estimated_missing_silent;
    if (t.silent_writers > 0) {
      silent_topics +=
          fmt::format("{}{} {}", silent_topics.empty() ? "" : ", ", t.topic, t.silent_writers);
    }
    missing += t.gaps.missing;
    gaps += t.gaps.gaps;
    dds_lost += t.dds_lost;
    dropped += t.queue_dropped;
    if (t.gaps.missing > 0) {
      per_topic += fmt::format("{}{} {} in {}", per_topic.empty() ? "" : ", ", t.topic,
                               t.gaps.missing, t.gaps.gaps);
    }
    if (largest == nullptr || t.gaps.largest.missing > largest->gaps.largest.missing) {
      largest = &t;
    }
  }
  std::string line = fmt::format("missing {} samples in {} gaps", missing, gaps);
  if (missing > 0 && largest != nullptr) {
    line += fmt::format(" ({}; the largest: {} {} samples over {:.0f} ms)", per_topic,
                        largest->topic, largest->gaps.largest.missing,
                        static_cast<double>(largest->gaps.largest.span_ns) * 1e-6);
  }
  return line +
         fmt::format("; Fast DDS reported {} lost; dropped {} (queue overflow)", dds_lost, dropped);
}

void Recorder::log_status(bool final_report) {
  const RecordingSummary s = summary();
  std::uint64_t missing = 0;
  std::uint64_t rows = 0;
  std::string recorded;
  for (const auto& t : s.topics) {
    missing += t.gaps.missing;
    rows += t.recorded;
    recorded += fmt::format("{}{} {}", recorded.empty() ? "" : ", ", t.recorded, t.topic);
  }
  const bool new_loss = missing > missing_at_last_status_;
  missing_at_last_status_ = missing;
  const auto level =
      new_loss || (final_report && missing > 0) ? spdlog::level::warn : spdlog::level::info;
  if (!final_report) {
    spdlog::log(level, "recording: {} rows; {}", rows, counts_line(s));
    return;
  }
  spdlog::log(level, "recorded {}; {}", recorded, counts_line(s));
  std::size_t lines = 0;
  for (const auto& t : s.topics) {
    for (const auto& r : t.writers) {
      const WriterGaps& w = r.gaps;
      if ((w.missing == 0 && w.sequence_missing == 0 && !r.silent_while_alive) ||
          lines >= kMaxWriterLines) {
        continue;
      }
      ++lines;
      spdlog::warn(
          "{} writer {:016x} (joint {}): {} samples missing in {} gaps ({} across a restart), "
          "the largest {} samples over {:.0f} ms; {} {} values skipped{}",
          t.topic, w.writer_id, w.joint_id, w.missing, w.gaps, w.missing_across_restart,
          w.largest.missing, static_cast<double>(w.largest.span_ns) * 1e-6, w.sequence_missing,
          t.sequence_field.empty() ? "sequence" : t.sequence_field,
          r.silent_while_alive
              ? fmt::format("; alive but silent for the last {:.1f} s: about {} samples lost",
                            static_cast<double>(r.silence.silent_ns) * 1e-9,
                            r.silence.estimated_missing)
              : std::string());
    }
  }
}

int Recorder::run() {
  spdlog::info("recording every topic to {} (flush every {} s; gaps in {})",
               options_.out_dir.string(), options_.flush_interval_s, summary_path_);
  const auto interval = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(options_.flush_interval_s));
  auto next_flush = std::chrono::steady_clock::now() + interval;
  auto next_status = std::chrono::steady_clock::now() + kStatusInterval;
  // One wake-up per flush or status line, not one every 20 ms (docs/performance.md); a stop
  // signal ends the sleep at once.
  while (!service::stop_requested()) {
    service::sleep_until_stop_or(std::min(next_flush, next_status));
    if (service::stop_requested()) {
      break;
    }
    const auto now = std::chrono::steady_clock::now();
    if (now >= next_flush) {
      flush_all();
      note_liveness();
      write_summary_file();
      next_flush = std::max(next_flush + interval, now);
    }
    if (now >= next_status) {
      log_status(false);
      next_status = std::max(next_status + kStatusInterval, now);
    }
  }
  // Silence is judged at the stop, with the peers alive at the last flush: by the time the stop
  // is seen here the others, stopped by the same launcher, may have left.
  stop_ns_ = realtime_ns();
  std::apply([](auto&... topic) { (topic->stop_reading(), ...); }, topics_);
  complete_ = flush_all();
  write_summary_file();
  log_status(true);

  std::uint64_t dropped = 0;
  std::apply([&](const auto&... topic) { ((dropped += topic->dropped()), ...); }, topics_);
  if (dropped > 0) {
    spdlog::error(
        "{} samples were dropped: the writer fell behind the queue limit of {} per "
        "topic",
        dropped, options_.queue_limit);
  }
  return dropped > 0 || write_failed_ || summary_failed_ ? 1 : 0;
}

}  // namespace mrac::recorder
