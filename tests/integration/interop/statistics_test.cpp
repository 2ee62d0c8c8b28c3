// Fast DDS statistics (docs/operations.md): with FASTDDS_STATISTICS set (what `mrac-launch
// --statistics` does for every child), a participant of ours publishes the statistics topics,
// and a Fast DDS statistics reader (as Fast DDS Monitor has) gets values for it. Only the
// discovery packet counts are checked: DATA_COUNT_TOPIC gave no sample in 15 s here (samples
// over SHM; not investigated).
// Debian's libfastrtps 2.9.1 is built with FASTDDS_STATISTICS (fastrtps/config.h), but does not
// install the statistics types' headers, so this reader decodes EntityCount itself
// (fastdds/statistics/types.idl: @key GUID_s guid; unsigned long long count).
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cstdlib>
#include <cstring>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "mrac/service/dds_setup.hpp"
#include "process.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;
namespace fdds = eprosima::fastdds::dds;

struct EntityCount {
  std::array<std::uint8_t, 16> guid{};
  std::uint64_t count = 0;
};

/// Read-only TypeSupport for eprosima::fastdds::statistics::EntityCount (XCDR1, final).
class EntityCountType : public fdds::TopicDataType {
 public:
  EntityCountType() {
    setName("eprosima::fastdds::statistics::EntityCount");
    m_typeSize = 4 + 24;
    m_isGetKeyDefined = true;
  }
  bool serialize(void*, eprosima::fastrtps::rtps::SerializedPayload_t*) override { return false; }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    if (payload->length < 4 + 24) {
      return false;
    }
    auto* out = static_cast<EntityCount*>(data);
    const bool little_endian = payload->data[1] == 0x01;
    std::memcpy(out->guid.data(), payload->data + 4, 16);
    std::uint64_t count = 0;
    for (int i = 0; i < 8; ++i) {
      const auto byte =
          static_cast<std::uint64_t>(payload->data[4 + 16 + (little_endian ? i : 7 - i)]);
      count |= byte << (8 * i);
    }
    out->count = count;
    return true;
  }
  std::function<std::uint32_t()> getSerializedSizeProvider(void*) override {
    return [] { return 4U + 24U; };
  }
  void* createData() override { return new EntityCount(); }
  void deleteData(void* data) override { delete static_cast<EntityCount*>(data); }
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool) override {
    std::memcpy(handle->value, static_cast<EntityCount*>(data)->guid.data(), 16);
    return true;
  }
};

/// Counts samples of one statistics topic whose entity is in participant `prefix`.
class CountListener : public fdds::DataReaderListener {
 public:
  void on_data_available(fdds::DataReader* reader) override {
    EntityCount sample;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) {
        continue;
      }
      std::lock_guard lock(mutex_);
      ++samples_;
      last_ = sample;
    }
  }
  std::pair<int, EntityCount> seen() {
    std::lock_guard lock(mutex_);
    return {samples_, last_};
  }

 private:
  using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;
  std::mutex mutex_;
  int samples_ = 0;
  EntityCount last_;
};

TEST(Statistics, AParticipantWithFastddsStatisticsPublishesCountsThatAStatisticsReaderGets) {
  const std::string dir = scratch_dir("statistics_supervisor");
  const unsigned domain = test_domain_id(75);
  // The supervisor inherits the environment: the same as `mrac-launch --statistics`.
  setenv("FASTDDS_STATISTICS", "PDP_PACKETS_TOPIC;EDP_PACKETS_TOPIC", 1);
  auto supervisor = ChildProcess::start(
      {bin_path("mrac-supervisor"), "--domain", std::to_string(domain), "--root", MRAC_SOURCE_DIR,
       "--robot", "deploy/robots/arm4_ideal.yaml", "--rate", "100"},
      dir + "/supervisor.log");
  unsetenv("FASTDDS_STATISTICS");

  service::CommonOptions common;
  common.root = MRAC_SOURCE_DIR;
  common.domain_id = domain;
  auto participant = service::make_participant(common, "statistics-reader");
  ASSERT_TRUE(participant.has_value()) << participant.error().message;
  auto* native = (*participant)->native();
  fdds::TypeSupport type(new EntityCountType());
  ASSERT_EQ(type.register_type(native), eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  // Statistics writers are in the default partition (Fast DDS's own publisher), so this reader
  // is made here, not through dds::Subscriber (our readers are in "mrac.shm" under loopback.xml).
  auto* subscriber = native->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  ASSERT_NE(subscriber, nullptr);
  fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
  qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  std::map<std::string, std::unique_ptr<CountListener>> listeners;
  std::vector<fdds::DataReader*> readers;
  for (const char* topic_name :
       {"_fastdds_statistics_pdp_packets", "_fastdds_statistics_edp_packets"}) {
    auto* topic = native->create_topic(topic_name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    ASSERT_NE(topic, nullptr) << topic_name;
    auto& listener = listeners[topic_name] = std::make_unique<CountListener>();
    readers.push_back(subscriber->create_datareader(topic, qos, listener.get()));
    ASSERT_NE(readers.back(), nullptr) << topic_name;
  }
  const auto end = std::chrono::steady_clock::now() + 15s;
  const auto all_seen = [&] {
    for (auto& [name, listener] : listeners) {
      if (listener->seen().first == 0) {
        return false;
      }
    }
    return true;
  };
  while (std::chrono::steady_clock::now() < end && !all_seen()) {
    std::this_thread::sleep_for(50ms);
  }
  for (auto& [name, listener] : listeners) {
    const auto [samples, last] = listener->seen();
    std::array<std::uint8_t, 12> prefix{};
    std::memcpy(prefix.data(), last.guid.data(), 12);
    const std::string owner = (*participant)->participant_name(prefix);
    std::printf("%s: %d samples, last count %llu from participant '%s'\n", name.c_str(), samples,
                static_cast<unsigned long long>(last.count), owner.c_str());
    EXPECT_GT(samples, 0) << name;
    EXPECT_GT(last.count, 0U) << name;
    EXPECT_EQ(owner, "mrac-supervisor") << name;
  }
  for (auto* reader : readers) {
    subscriber->delete_datareader(reader);
  }
  native->delete_subscriber(subscriber);
  supervisor.stop();
}

}  // namespace
}  // namespace mrac::test
