#pragma once
/// A typed DDS reader on one topic with a named QoS preset. Samples are delivered from the
/// Fast DDS listener thread (measured: about half the latency of a WaitSet, and no losses).
#include <atomic>
#include <cstdint>
#include <cstring>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "mrac/dds/joint_filter.hpp"
#include "mrac/dds/participant.hpp"
#include "mrac/dds/topics.hpp"

namespace mrac::dds {

/// Per-sample metadata in plain types.
struct SampleMeta {
  std::int64_t source_stamp_ns = 0;      ///< writer's source timestamp
  std::int64_t reception_stamp_ns = 0;   ///< when Fast DDS received it
  std::uint64_t writer_id = 0;           ///< stable per writer (hash of its GUID)
  std::uint64_t writer_participant = 0;  ///< the writer's participant (participant_key)
  std::int64_t writer_sequence = 0;      ///< the writer's RTPS sequence number
};

struct SubscriberStats {
  std::uint64_t samples = 0;
  std::uint64_t deadline_missed_raw = 0;     ///< every deadline-missed callback
  std::uint64_t deadline_missed_events = 0;  ///< debounced: one per outage
  std::int32_t alive_writers = 0;
  std::int32_t not_alive_writers = 0;
  std::int32_t matched = 0;
  std::uint64_t samples_lost = 0;  ///< Fast DDS's sample-lost status: total_count
};

template <class T>
struct SubscriberCallbacks {
  /// Each valid sample, on the listener thread. Real-time: must not block.
  std::function<void(const T&, const SampleMeta&)> on_sample;
  /// The first deadline miss of an outage (debounced; raw misses are only counted).
  std::function<void()> on_deadline_missed;
  /// Liveliness changed: writers alive / not alive (MANUAL_BY_TOPIC lease expired).
  std::function<void(std::int32_t alive, std::int32_t not_alive)> on_liveliness_changed;
};

/// A content filter, e.g. joint_filter(2). `filter_class` empty: Fast DDS's SQL filter.
struct ContentFilter {
  std::string expression;
  std::vector<std::string> parameters;
  std::string filter_class;
};

/// Only joint `joint_id`'s samples (plus any with a joint_id outside 1-4, to be rejected and
/// counted by the reader); see joint_filter.hpp for where the filtering happens.
inline ContentFilter joint_filter(int joint_id) {
  return {kJointFilterExpression, {std::to_string(joint_id)}, kJointFilterClass};
}

template <class T>
class Subscriber {
 public:
  static Result<std::unique_ptr<Subscriber>> create(
      Participant& participant, const TopicQos& qos, SubscriberCallbacks<T> callbacks,
      const ContentFilter& filter = {}, std::string topic_name = TopicTraits<T>::kName) {
    eprosima::fastdds::dds::TypeSupport type(new typename TopicTraits<T>::PubSubType());
    Result<eprosima::fastdds::dds::TopicDescription*> topic = fail("no topic");
    if (filter.expression.empty()) {
      auto plain = participant.topic(topic_name, type);
      if (plain) {
        topic = *plain;
      } else {
        topic = std::unexpected(plain.error());
      }
    } else {
      topic = participant.filtered_topic(topic_name, type, filter.expression, filter.parameters,
                                         filter.filter_class);
    }
    if (!topic) {
      return std::unexpected(topic.error());
    }
    auto reader_qos = participant.reader_qos(qos);
    if (!reader_qos) {
      return std::unexpected(reader_qos.error());
    }
    if constexpr (TopicTraits<T>::kExclusiveOwnership) {
      apply_exclusive_ownership(*reader_qos);
    }
    auto entity = participant.subscriber(qos.partition);
    if (!entity) {
      return std::unexpected(entity.error());
    }
    std::unique_ptr<Subscriber> self(new Subscriber(*entity, std::move(callbacks)));
    self->reader_ = self->entity_->create_datareader(*topic, *reader_qos, &self->listener_);
    if (self->reader_ == nullptr) {
      return fail("cannot create a DDS reader on topic '" + topic_name + "'");
    }
    return self;
  }

  ~Subscriber() {
    if (reader_ != nullptr) {
      reader_->set_listener(nullptr);
      entity_->delete_datareader(reader_);
    }
  }
  Subscriber(const Subscriber&) = delete;
  Subscriber& operator=(const Subscriber&) = delete;

  SubscriberStats stats() const noexcept {
    const auto& l = listener_;
    return {l.samples.load(),   l.deadline_raw.load(), l.deadline_events.load(), l.alive.load(),
            l.not_alive.load(), l.matched.load(),      l.samples_lost.load()};
  }

 private:
  struct Listener : eprosima::fastdds::dds::DataReaderListener {
    explicit Listener(SubscriberCallbacks<T> cb) : callbacks(std::move(cb)) {}

    void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
      // Two transports may call in from two threads; the flag keeps `sample` single-owner.
      while (busy.test_and_set(std::memory_order_acquire)) {
      }
      eprosima::fastdds::dds::SampleInfo info;
      while (reader->take_next_sample(&sample, &info) ==
             eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) {
          continue;
        }
        samples.fetch_add(1, std::memory_order_relaxed);
        in_outage.store(false, std::memory_order_relaxed);
        if (callbacks.on_sample) {
          callbacks.on_sample(sample, meta_of(info));
        }
      }
      busy.clear(std::memory_order_release);
    }

    void on_requested_deadline_missed(
        eprosima::fastdds::dds::DataReader*,
        const eprosima::fastdds::dds::RequestedDeadlineMissedStatus&) override {
      deadline_raw.fetch_add(1, std::memory_order_relaxed);
      if (!in_outage.exchange(true, std::memory_order_relaxed)) {
        deadline_events.fetch_add(1, std::memory_order_relaxed);
        if (callbacks.on_deadline_missed) {
          callbacks.on_deadline_missed();
        }
      }
    }

    void on_liveliness_changed(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::LivelinessChangedStatus& s) override {
      alive.store(s.alive_count);
      not_alive.store(s.not_alive_count);
      if (callbacks.on_liveliness_changed) {
        callbacks.on_liveliness_changed(s.alive_count, s.not_alive_count);
      }
    }

    void on_subscription_matched(
        eprosima::fastdds::dds::DataReader*,
        const eprosima::fastdds::dds::SubscriptionMatchedStatus& s) override {
      matched.store(s.current_count);
    }

    void on_sample_lost(eprosima::fastdds::dds::DataReader*,
                        const eprosima::fastdds::dds::SampleLostStatus& s) override {
      samples_lost.store(static_cast<std::uint64_t>(s.total_count), std::memory_order_relaxed);
    }

    static SampleMeta meta_of(const eprosima::fastdds::dds::SampleInfo& info) {
      SampleMeta meta;
      meta.source_stamp_ns = static_cast<std::int64_t>(info.source_timestamp.to_ns());
      meta.reception_stamp_ns = static_cast<std::int64_t>(info.reception_timestamp.to_ns());
      std::uint64_t a = 0;
      std::uint64_t b = 0;
      std::memcpy(&a, info.publication_handle.value, 8);
      std::memcpy(&b, info.publication_handle.value + 8, 8);
      meta.writer_id = a ^ (b * 0x9E3779B97F4A7C15ULL);
      meta.writer_participant = participant_key(info.publication_handle.value);
      meta.writer_sequence =
          static_cast<std::int64_t>(info.sample_identity.sequence_number().to64long());
      return meta;
    }

    SubscriberCallbacks<T> callbacks;
    T sample;
    std::atomic_flag busy = ATOMIC_FLAG_INIT;
    std::atomic<bool> in_outage{false};
    std::atomic<std::uint64_t> samples{0};
    std::atomic<std::uint64_t> deadline_raw{0};
    std::atomic<std::uint64_t> deadline_events{0};
    std::atomic<std::int32_t> alive{0};
    std::atomic<std::int32_t> not_alive{0};
    std::atomic<std::int32_t> matched{0};
    std::atomic<std::uint64_t> samples_lost{0};
  };

  Subscriber(eprosima::fastdds::dds::Subscriber* entity, SubscriberCallbacks<T> callbacks)
      : entity_(entity), listener_(std::move(callbacks)) {}

  eprosima::fastdds::dds::Subscriber* entity_;
  Listener listener_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

}  // namespace mrac::dds
