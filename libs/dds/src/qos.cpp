#include "mrac/dds/qos.hpp"

#include <algorithm>

namespace mrac::dds {
namespace {

eprosima::fastrtps::Duration_t to_duration(std::chrono::nanoseconds ns) {
  const auto sec = std::chrono::duration_cast<std::chrono::seconds>(ns);
  return eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(sec.count()),
                                        static_cast<std::uint32_t>((ns - sec).count()));
}

template <class Qos>
void apply_common(const TopicQos& qos, Qos& target) {
  if (qos.deadline.count() > 0) {
    target.deadline().period = to_duration(qos.deadline);
  }
  if (qos.liveliness_lease.count() > 0) {
    target.liveliness().lease_duration = to_duration(qos.liveliness_lease);
  }
}

}  // namespace

const char* preset_name(QosPreset preset) {
  switch (preset) {
    case QosPreset::kLoop:
      return "loop";
    case QosPreset::kState:
      return "state";
    case QosPreset::kCommand:
      return "command";
    case QosPreset::kStatus:
      return "status";
    case QosPreset::kResult:
      return "result";
    case QosPreset::kRecord:
      return "record";
    case QosPreset::kRecordState:
      return "record_state";
    case QosPreset::kRequest:
      return "request";
  }
  return "status";
}

TopicQos loop_qos(std::chrono::nanoseconds period) {
  using std::chrono::milliseconds;
  TopicQos qos;
  qos.preset = QosPreset::kLoop;
  qos.deadline = std::max<std::chrono::nanoseconds>(3 * period, milliseconds(3));
  qos.liveliness_lease = std::max<std::chrono::nanoseconds>(5 * period, milliseconds(20));
  return qos;
}

TopicQos joint_command_qos(std::chrono::nanoseconds period, std::uint32_t ownership_strength) {
  TopicQos qos = loop_qos(period);
  qos.liveliness_lease = std::max<std::chrono::nanoseconds>(period, std::chrono::milliseconds(5));
  qos.ownership_strength = ownership_strength;
  return qos;
}

TopicQos watch_qos() {
  TopicQos qos;
  qos.preset = QosPreset::kLoop;
  return qos;
}

TopicQos joint_state_reader_qos(std::chrono::nanoseconds period) {
  TopicQos qos = loop_qos(period);
  qos.liveliness_lease = std::chrono::nanoseconds(0);
  return qos;
}

TopicQos joint_command_watch_qos(std::chrono::nanoseconds period) {
  TopicQos qos = loop_qos(period);
  qos.deadline = std::chrono::nanoseconds(0);
  return qos;
}

void apply_exclusive_ownership(const TopicQos& qos, eprosima::fastdds::dds::DataWriterQos& writer) {
  writer.ownership().kind = eprosima::fastdds::dds::EXCLUSIVE_OWNERSHIP_QOS;
  writer.ownership_strength().value = qos.ownership_strength;
}

void apply_exclusive_ownership(eprosima::fastdds::dds::DataReaderQos& reader) {
  reader.ownership().kind = eprosima::fastdds::dds::EXCLUSIVE_OWNERSHIP_QOS;
}

void apply(const TopicQos& qos, eprosima::fastdds::dds::DataWriterQos& writer) {
  apply_common(qos, writer);
  if (qos.liveliness_lease.count() > 0) {
    // Assert well inside the lease; MANUAL_BY_TOPIC writers also assert on every write.
    writer.liveliness().announcement_period = to_duration(qos.liveliness_lease / 2);
  }
}

void apply(const TopicQos& qos, eprosima::fastdds::dds::DataReaderQos& reader) {
  apply_common(qos, reader);
}

std::string joint_partition(int joint_id) { return "joint" + std::to_string(joint_id); }

}  // namespace mrac::dds
