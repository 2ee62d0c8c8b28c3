#pragma once
/// A typed DDS writer on one topic with a named QoS preset.
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstddef>
#include <cstring>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>

#include "mrac/dds/participant.hpp"
#include "mrac/dds/topics.hpp"

namespace mrac::dds {

struct PublisherStats {
  std::uint64_t written = 0;
  std::uint64_t write_errors = 0;
  std::int32_t matched = 0;
};

template <class T>
class Publisher {
 public:
  /// Creates the writer on topic `TopicTraits<T>::kName` (or `topic_name` when given).
  static Result<std::unique_ptr<Publisher>> create(Participant& participant, const TopicQos& qos,
                                                   std::string topic_name = TopicTraits<T>::kName) {
    auto topic = participant.topic(
        topic_name,
        eprosima::fastdds::dds::TypeSupport(new typename TopicTraits<T>::PubSubType()));
    if (!topic) {
      return std::unexpected(topic.error());
    }
    auto writer_qos = participant.writer_qos(qos);
    if (!writer_qos) {
      return std::unexpected(writer_qos.error());
    }
    if constexpr (TopicTraits<T>::kExclusiveOwnership) {
      apply_exclusive_ownership(qos, *writer_qos);
    }
    auto entity = participant.publisher(qos.partition);
    if (!entity) {
      return std::unexpected(entity.error());
    }
    std::unique_ptr<Publisher> self(new Publisher(participant, *entity));
    self->writer_ = self->entity_->create_datawriter(*topic, *writer_qos, &self->listener_);
    if (self->writer_ == nullptr) {
      return fail("cannot create a DDS writer on topic '" + topic_name + "'");
    }
    return self;
  }

  ~Publisher() {
    if (writer_ != nullptr) {
      entity_->delete_datawriter(writer_);
    }
  }
  Publisher(const Publisher&) = delete;
  Publisher& operator=(const Publisher&) = delete;

  /// Real-time: no allocation with the preallocated history policy of the loop preset.
  bool write(const T& sample) noexcept {
    // Fast DDS takes a non-const pointer but does not modify the sample.
    const bool ok = writer_->write(const_cast<T*>(&sample));  // NOLINT(cppcoreguidelines-pro-type-const-cast)
    (ok ? written_ : write_errors_).fetch_add(1, std::memory_order_relaxed);
    return ok;
  }

  PublisherStats stats() const noexcept {
    return {written_.load(std::memory_order_relaxed), write_errors_.load(std::memory_order_relaxed),
            listener_.matched.load(std::memory_order_relaxed)};
  }
  std::int32_t matched() const noexcept { return listener_.matched.load(); }

  /// Set-up/CLI use: waits until `count` readers matched, up to `timeout`.
  bool wait_for_matched(std::int32_t count, std::chrono::milliseconds timeout) const {
    return poll_until([&] { return matched() >= count; }, timeout);
  }

  /// Set-up/CLI use: waits until a reader of a participant named `participant_name` matched.
  bool wait_for_reader_of(const std::string& participant_name,
                          std::chrono::milliseconds timeout) const {
    return poll_until([&] { return has_reader_of(participant_name); }, timeout);
  }

  /// Set-up/CLI use: waits until `count` readers of the participant named `participant_name`
  /// matched (a participant may read one topic with several readers of different QoS).
  bool wait_for_readers_of(const std::string& participant_name, std::size_t count,
                           std::chrono::milliseconds timeout) const {
    return poll_until([&] { return readers_of(participant_name) >= count; }, timeout);
  }

  /// Whether a reader of the participant named `participant_name` is matched now.
  bool has_reader_of(const std::string& participant_name) const {
    return readers_of(participant_name) > 0;
  }

  /// How many readers of the participant named `participant_name` are matched now.
  std::size_t readers_of(const std::string& participant_name) const {
    std::lock_guard lock(listener_.readers_mutex);
    return static_cast<std::size_t>(
        std::count_if(listener_.reader_prefixes.begin(), listener_.reader_prefixes.end(),
                      [&](const auto& prefix) {
                        return participant_.participant_name(prefix) == participant_name;
                      }));
  }

  /// RELIABLE topics: waits until every matched reader acknowledged what was written.
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout) {
    const auto sec = std::chrono::duration_cast<std::chrono::seconds>(timeout);
    const eprosima::fastrtps::Duration_t max_wait(
        static_cast<std::int32_t>(sec.count()),
        static_cast<std::uint32_t>(std::chrono::nanoseconds(timeout - sec).count()));
    return writer_->wait_for_acknowledgments(max_wait) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }

 private:
  template <class Done>
  static bool poll_until(Done done, std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (!done()) {
      if (std::chrono::steady_clock::now() >= end) {
        return false;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return true;
  }

  struct Listener : eprosima::fastdds::dds::DataWriterListener {
    void on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                                const eprosima::fastdds::dds::PublicationMatchedStatus& s) override {
      matched.store(s.current_count);
      std::array<std::uint8_t, 12> prefix{};
      std::memcpy(prefix.data(), s.last_subscription_handle.value, prefix.size());
      std::lock_guard lock(readers_mutex);
      if (s.current_count_change > 0) {
        reader_prefixes.push_back(prefix);
      } else if (s.current_count_change < 0) {
        const auto it = std::find(reader_prefixes.begin(), reader_prefixes.end(), prefix);
        if (it != reader_prefixes.end()) {
          reader_prefixes.erase(it);
        }
      }
    }
    std::atomic<std::int32_t> matched{0};
    mutable std::mutex readers_mutex;  // set-up only: matching, never the write path
    std::vector<std::array<std::uint8_t, 12>> reader_prefixes;  ///< one entry per matched reader
  };

  Publisher(Participant& participant, eprosima::fastdds::dds::Publisher* entity)
      : participant_(participant), entity_(entity) {}

  Participant& participant_;
  eprosima::fastdds::dds::Publisher* entity_;
  Listener listener_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  std::atomic<std::uint64_t> written_{0};
  std::atomic<std::uint64_t> write_errors_{0};
};

/// One writer of `T` per joint 1..N, each in its joint's partition (TopicQos::partition): a
/// joint's controller is sent only that joint's samples; default-partition readers get all.
template <class T, std::size_t N>
Result<std::array<std::unique_ptr<Publisher<T>>, N>> joint_publishers(Participant& participant,
                                                                      TopicQos qos) {
  std::array<std::unique_ptr<Publisher<T>>, N> out;
  for (std::size_t i = 0; i < N; ++i) {
    qos.partition = joint_partition(static_cast<int>(i) + 1);
    auto pub = Publisher<T>::create(participant, qos);
    if (!pub) {
      return std::unexpected(pub.error());
    }
    out[i] = std::move(*pub);
  }
  return out;
}

}  // namespace mrac::dds
