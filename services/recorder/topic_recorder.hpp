#pragma once
// One topic's recording: a DDS reader whose listener only copies each sample into a bounded
// queue, and a CSV file that the writer thread fills from that queue at every flush, counting
// the gaps in each writer's sequence numbers as it goes.
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "csv_fields.hpp"
#include "csv_file.hpp"
#include "gap_counter.hpp"
#include "mrac/common/clock.hpp"
#include "mrac/dds/named_peers.hpp"
#include "mrac/dds/subscriber.hpp"
#include "sample_ids.hpp"
#include "summary.hpp"

namespace mrac::recorder {

template <class T>
class TopicRecorder {
 public:
  using Sample = T;

  /// Opens `<dir>/<Topic>.csv` and creates the reader. A new recording truncates the file and
  /// writes the header; `previous` (a restart into the same recording) keeps every whole row,
  /// reads them back into the gap count, with the writers' participants from the previous
  /// summary, and appends after them. `second_qos`: a second reader of the topic with that QoS
  /// (a writer both readers match delivers each sample twice; the second is not recorded and
  /// not counted as a duplicate).
  static Result<std::unique_ptr<TopicRecorder>> create(dds::Participant& participant,
                                                       const dds::TopicQos& qos,
                                                       const std::filesystem::path& dir,
                                                       std::size_t queue_limit,
                                                       const PreviousRun* previous,
                                                       const dds::TopicQos* second_qos = nullptr) {
    const bool append = previous != nullptr;
    std::unique_ptr<TopicRecorder> self(new TopicRecorder(queue_limit));
    self->path_ = (dir / (std::string(dds::TopicTraits<T>::kName) + ".csv")).string();
    std::string header = "receive_ns,writer_id,writer_sequence";
    T blank;
    HeaderVisitor visitor(header);
    visit_fields(blank, visitor);
    auto file = append ? reopen_csv(self->path_, header, id_columns<T>(),
                                    [raw = self.get()](const SampleIds& ids) {
                                      (void)raw->gaps_.observe(ids, true);
                                    })
                       : create_csv(self->path_, header);
    if (!file) {
      return std::unexpected(file.error());
    }
    self->file_ = *file;
    self->recorded_ = file->rows;
    if (previous != nullptr) {
      if (const auto it = previous->participants.find(dds::TopicTraits<T>::kName);
          it != previous->participants.end()) {
        for (const auto& [writer_id, key] : it->second) {
          self->gaps_.set_participant(writer_id, key);
        }
      }
    }
    dds::SubscriberCallbacks<T> callbacks;
    callbacks.on_sample = [raw = self.get()](const T& sample, const dds::SampleMeta& meta) {
      raw->enqueue(sample, meta);
    };
    if (second_qos != nullptr) {
      auto second = dds::Subscriber<T>::create(participant, *second_qos, callbacks);
      if (!second) {
        return std::unexpected(second.error());
      }
      self->second_subscriber_ = std::move(*second);
    }
    auto subscriber = dds::Subscriber<T>::create(participant, qos, std::move(callbacks));
    if (!subscriber) {
      return std::unexpected(subscriber.error());
    }
    self->subscriber_ = std::move(*subscriber);
    return self;
  }

  ~TopicRecorder() {
    subscriber_.reset();
    second_subscriber_.reset();
    if (file_.fd >= 0) {
      close(file_.fd);
    }
  }
  TopicRecorder(const TopicRecorder&) = delete;
  TopicRecorder& operator=(const TopicRecorder&) = delete;

  /// Deletes the reader: no callback runs after this returns.
  void stop_reading() {
    note_dds_lost();
    subscriber_.reset();
    second_subscriber_.reset();
  }

  /// Writer thread: counts and formats every queued sample (a duplicate of a recorded one is
  /// skipped) and writes whole rows to the file.
  Result<void> flush() {
    {
      std::lock_guard lock(mutex_);
      draining_.swap(pending_);
    }
    note_dds_lost();
    for (const auto& entry : draining_) {
      SampleIds ids =
          sample_ids(entry.sample, entry.writer_id, entry.writer_sequence, entry.receive_ns);
      ids.participant = entry.writer_participant;
      if (second_subscriber_ && gaps_.seen(ids)) {
        continue;  // the same sample through the other reader
      }
      if (gaps_.observe(ids) == GapCounter::Verdict::kDuplicate) {
        continue;
      }
      append_number(entry.receive_ns);
      buffer_ += ',';
      append_number(entry.writer_id);
      buffer_ += ',';
      append_number(entry.writer_sequence);
      RowVisitor row(buffer_);
      visit_fields(entry.sample, row);
      buffer_ += '\n';
      ++recorded_;
    }
    draining_.clear();
    return write_buffer();
  }

  const std::string& path() const { return path_; }
  /// Rows in the file (those of earlier runs included).
  std::uint64_t recorded() const { return recorded_; }
  /// Samples over the queue limit in this run.
  std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }
  const GapCounter& gaps() const { return gaps_; }
  const CsvFile& file() const { return file_; }

  /// Notes which writers' participants are alive now (`peers`), for summary(): called after
  /// every flush while running.
  void note_liveness(const dds::NamedPeers& peers) {
    const auto& writers = gaps_.writers();
    alive_.resize(writers.size());
    for (std::size_t i = 0; i < writers.size(); ++i) {
      alive_[i] = writers[i].participant != 0 && peers.contains(writers[i].participant);
    }
  }

  /// The topic's part of summary.json at `now_ns` (the counts of this run only, for dds_lost
  /// and queue_dropped), with the liveness last noted.
  TopicSummary summary(std::int64_t now_ns) const {
    TopicSummary s;
    s.topic = dds::TopicTraits<T>::kName;
    s.sequence_field = id_columns<T>().sequence;
    s.recorded = recorded_;
    s.gaps = gaps_.totals();
    s.dds_lost = dds_lost_;
    s.queue_dropped = dropped();
    s.partial_rows_cut = file_.partial_bytes > 0 ? 1 : 0;
    const auto& writers = gaps_.writers();
    for (std::size_t i = 0; i < writers.size(); ++i) {
      s.writers.push_back(report_writer(writers[i], i < alive_.size() && alive_[i], now_ns));
      if (s.writers.back().silent_while_alive) {
        ++s.silent_writers;
        s.estimated_missing_silent += s.writers.back().silence.estimated_missing;
      }
    }
    return s;
  }

 private:
  struct Entry {
    T sample;
    std::int64_t receive_ns;
    std::uint64_t writer_id;
    std::uint64_t writer_participant;
    std::int64_t writer_sequence;
  };

  explicit TopicRecorder(std::size_t queue_limit) : queue_limit_(queue_limit) {
    pending_.reserve(kInitialCapacity);
    draining_.reserve(kInitialCapacity);
  }

  // Listener thread: no I/O, one short critical section.
  void enqueue(const T& sample, const dds::SampleMeta& meta) {
    const std::int64_t receive_ns = realtime_ns();
    std::lock_guard lock(mutex_);
    if (pending_.size() >= queue_limit_) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    pending_.push_back(
        Entry{sample, receive_ns, meta.writer_id, meta.writer_participant, meta.writer_sequence});
  }

  void note_dds_lost() {
    if (subscriber_) {
      dds_lost_ = subscriber_->stats().samples_lost +
                  (second_subscriber_ ? second_subscriber_->stats().samples_lost : 0);
    }
  }

  template <class Int>
  void append_number(Int value) {
    char buffer[24];
    buffer_.append(buffer, std::to_chars(buffer, buffer + sizeof buffer, value).ptr);
  }

  Result<void> write_buffer() {
    const std::size_t written = write_all(file_.fd, buffer_.data(), buffer_.size());
    const bool complete = written == buffer_.size();
    const std::string why = complete ? std::string() : std::strerror(errno);
    buffer_.erase(0, written);  // the rest is retried at the next flush
    if (!complete) {
      return fail("cannot write '" + path_ + "': " + why);
    }
    return {};
  }

  static constexpr std::size_t kInitialCapacity = 4096;

  std::size_t queue_limit_;
  std::mutex mutex_;
  std::vector<Entry> pending_;   // filled by the listener
  std::vector<Entry> draining_;  // formatted by the writer thread
  std::atomic<std::uint64_t> dropped_{0};
  std::uint64_t recorded_ = 0;
  std::uint64_t dds_lost_ = 0;
  GapCounter gaps_;
  std::vector<bool> alive_;  // per gaps_.writers(), as last noted
  std::string path_;
  CsvFile file_;
  std::string buffer_;
  std::unique_ptr<dds::Subscriber<T>> second_subscriber_;  // destroyed first with subscriber_
  std::unique_ptr<dds::Subscriber<T>> subscriber_;         // last: destroyed first
};

}  // namespace mrac::recorder
