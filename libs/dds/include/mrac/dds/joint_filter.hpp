#pragma once
/// A content filter on the per-joint topics (JointState, JointSetpoint, JointCommand,
/// ControllerStatus) that needs no TypeObject: it reads the `@key uint32 joint_id`, the first
/// member of each of these types, straight from the CDR payload.
///
/// Fast DDS's default SQL filter needs the type's TypeObject, and generating it (`-typeobject`)
/// breaks the match with other DDS implementations. Every participant of this project registers
/// this filter class, so that a writer could filter for the reader too. Fast DDS 2.9.1 does that
/// only for writers with an infinite liveliness lease, which the loop topics do not have: there
/// the reader filters on arrival, before deserialisation and the listener (docs/performance.md).
///
/// Expression `joint_id = %0` with one parameter 1-4. A sample passes when its joint_id is
/// that joint, or is outside 1-4 (so that the reader still sees, rejects and counts a wrong
/// joint_id), or its payload cannot be read (the reader's deserialization reports it).
#include <cstddef>
#include <cstdint>
#include <optional>

#include <fastdds/dds/topic/IContentFilter.hpp>
#include <fastdds/dds/topic/IContentFilterFactory.hpp>

namespace mrac::dds {

inline constexpr const char* kJointFilterClass = "MRAC_JOINT_ID";
inline constexpr const char* kJointFilterExpression = "joint_id = %0";

/// The joint_id of a CDR payload whose first member is a uint32 (with the 4-byte
/// encapsulation header first), or nullopt when it is too short or not plain CDR.
std::optional<std::uint32_t> payload_joint_id(const std::uint8_t* data,
                                              std::size_t length) noexcept;

// Fast DDS's filter interfaces have no virtual destructor; instances are only ever deleted as
// their own type (JointFilterFactory::delete_content_filter, the static factory never).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnon-virtual-dtor"
class JointFilter final : public eprosima::fastdds::dds::IContentFilter {
 public:
  explicit JointFilter(std::uint32_t joint_id) noexcept : joint_id_(joint_id) {}
  bool evaluate(const SerializedPayload& payload, const FilterSampleInfo& sample_info,
                const GUID_t& reader_guid) const override;
  std::uint32_t joint_id() const noexcept { return joint_id_; }

 private:
  std::uint32_t joint_id_;
};

/// Creates JointFilter instances; one static instance serves every participant.
class JointFilterFactory final : public eprosima::fastdds::dds::IContentFilterFactory {
 public:
  static JointFilterFactory& instance();
  ReturnCode_t create_content_filter(const char* filter_class_name, const char* type_name,
                                     const eprosima::fastdds::dds::TopicDataType* data_type,
                                     const char* filter_expression,
                                     const ParameterSeq& filter_parameters,
                                     eprosima::fastdds::dds::IContentFilter*& filter_instance) override;
  ReturnCode_t delete_content_filter(const char* filter_class_name,
                                     eprosima::fastdds::dds::IContentFilter* filter_instance) override;
};
#pragma GCC diagnostic pop

}  // namespace mrac::dds
