#pragma once
// One topic's recording: a DDS reader whose listener only copies each sample into a bounded
// queue, and a CSV file that the writer thread fills from that queue at every flush.
#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "csv_fields.hpp"
#include "mrac/common/clock.hpp"
#include "mrac/dds/subscriber.hpp"

namespace mrac::recorder {

template <class T>
class TopicRecorder {
 public:
  using Sample = T;

  /// Opens `<dir>/<Topic>.csv` (truncated; header written) and creates the reader.
  static Result<std::unique_ptr<TopicRecorder>> create(dds::Participant& participant,
                                                       const dds::TopicQos& qos,
                                                       const std::filesystem::path& dir,
                                                       std::size_t queue_limit) {
    std::unique_ptr<TopicRecorder> self(new TopicRecorder(queue_limit));
    self->path_ = (dir / (std::string(dds::TopicTraits<T>::kName) + ".csv")).string();
    self->fd_ = open(self->path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (self->fd_ < 0) {
      return fail("cannot create '" + self->path_ + "': " + std::strerror(errno));
    }
    self->buffer_ = "receive_ns,writer_id";
    T blank;
    HeaderVisitor header(self->buffer_);
    visit_fields(blank, header);
    self->buffer_ += '\n';
    if (auto ok = self->write_buffer(); !ok) {
      return std::unexpected(ok.error());
    }
    dds::SubscriberCallbacks<T> callbacks;
    callbacks.on_sample = [raw = self.get()](const T& sample, const dds::SampleMeta& meta) {
      raw->enqueue(sample, meta);
    };
    auto subscriber = dds::Subscriber<T>::create(participant, qos, std::move(callbacks));
    if (!subscriber) {
      return std::unexpected(subscriber.error());
    }
    self->subscriber_ = std::move(*subscriber);
    return self;
  }

  ~TopicRecorder() {
    subscriber_.reset();
    if (fd_ >= 0) {
      close(fd_);
    }
  }
  TopicRecorder(const TopicRecorder&) = delete;
  TopicRecorder& operator=(const TopicRecorder&) = delete;

  /// Deletes the reader: no callback runs after this returns.
  void stop_reading() { subscriber_.reset(); }

  /// Writer thread: formats every queued sample and writes whole rows to the file.
  Result<void> flush() {
    {
      std::lock_guard lock(mutex_);
      draining_.swap(pending_);
    }
    for (const auto& entry : draining_) {
      char buffer[24];
      buffer_.append(buffer, std::to_chars(buffer, buffer + sizeof buffer, entry.receive_ns).ptr);
      buffer_ += ',';
      buffer_.append(buffer, std::to_chars(buffer, buffer + sizeof buffer, entry.writer_id).ptr);
      RowVisitor row(buffer_);
      visit_fields(entry.sample, row);
      buffer_ += '\n';
    }
    recorded_ += draining_.size();
    draining_.clear();
    return write_buffer();
  }

  const std::string& path() const { return path_; }
  std::uint64_t recorded() const { return recorded_; }
  std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }

 private:
  struct Entry {
    T sample;
    std::int64_t receive_ns;
    std::uint64_t writer_id;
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
    pending_.push_back(Entry{sample, receive_ns, meta.writer_id});
  }

  Result<void> write_buffer() {
    std::size_t done = 0;
    while (done < buffer_.size()) {
      const ssize_t n = write(fd_, buffer_.data() + done, buffer_.size() - done);
      if (n < 0 && errno == EINTR) {
        continue;
      }
      if (n <= 0) {
        buffer_.erase(0, done);
        return fail("cannot write '" + path_ + "': " + std::strerror(errno));
      }
      done += static_cast<std::size_t>(n);
    }
    buffer_.clear();
    return {};
  }

  static constexpr std::size_t kInitialCapacity = 4096;

  std::size_t queue_limit_;
  std::mutex mutex_;
  std::vector<Entry> pending_;   // filled by the listener
  std::vector<Entry> draining_;  // formatted by the writer thread
  std::atomic<std::uint64_t> dropped_{0};
  std::uint64_t recorded_ = 0;
  std::string path_;
  int fd_ = -1;
  std::string buffer_;
  std::unique_ptr<dds::Subscriber<T>> subscriber_;  // last: destroyed first
};

}  // namespace mrac::recorder
