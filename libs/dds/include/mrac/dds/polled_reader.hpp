#pragma once
/// A typed DDS reader that nobody is called for: samples wait in the reader's history (its
/// preset's depth) until the owner takes them at its own rate with take_all(). For watchers
/// that do not close the loop; mrac-watch-probe measures what it changes (docs/performance.md).
#include <cstddef>
#include <fastdds/dds/core/status/StatusMask.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <memory>
#include <string>

#include "mrac/dds/participant.hpp"
#include "mrac/dds/topics.hpp"

namespace mrac::dds {

template <class T>
class PolledReader {
 public:
  static Result<std::unique_ptr<PolledReader>> create(Participant& participant,
                                                      const TopicQos& qos) {
    eprosima::fastdds::dds::TypeSupport type(new typename TopicTraits<T>::PubSubType());
    auto topic = participant.topic(TopicTraits<T>::kName, type);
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
    std::unique_ptr<PolledReader> self(new PolledReader(*entity));
    self->reader_ = (*entity)->create_datareader(*topic, *reader_qos, nullptr,
                                                 eprosima::fastdds::dds::StatusMask::none());
    if (self->reader_ == nullptr) {
      return fail("cannot create a DDS reader on topic '" + std::string(TopicTraits<T>::kName) +
                  "'");
    }
    return self;
  }

  ~PolledReader() {
    if (reader_ != nullptr) {
      entity_->delete_datareader(reader_);
    }
  }
  PolledReader(const PolledReader&) = delete;
  PolledReader& operator=(const PolledReader&) = delete;

  /// Takes every valid sample waiting now and calls `on_sample(sample)` for each, in order.
  /// Returns how many. One thread at a time.
  template <class OnSample>
  std::size_t take_all(OnSample&& on_sample) {
    std::size_t taken = 0;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader_->take_next_sample(&sample_, &info) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) {
        on_sample(static_cast<const T&>(sample_));
        ++taken;
      }
    }
    return taken;
  }

 private:
  explicit PolledReader(eprosima::fastdds::dds::Subscriber* entity) : entity_(entity) {}

  eprosima::fastdds::dds::Subscriber* entity_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  T sample_;
};

}  // namespace mrac::dds
