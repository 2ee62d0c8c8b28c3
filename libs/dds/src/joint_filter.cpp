#include "mrac/dds/joint_filter.hpp"

#include <charconv>
#include <cstring>
#include <string_view>

namespace mrac::dds {

using eprosima::fastrtps::types::ReturnCode_t;

std::optional<std::uint32_t> payload_joint_id(const std::uint8_t* data,
                                              std::size_t length) noexcept {
  // Encapsulation header: representation id (big-endian u16), options (u16). Plain CDR is
  // 0x0000 (big-endian) and 0x0001 (little-endian); the first member follows at offset 4.
  if (data == nullptr || length < 8 || data[0] != 0x00 || data[1] > 0x01) {
    return std::nullopt;
  }
  const std::uint8_t* v = data + 4;
  if (data[1] == 0x01) {
    return static_cast<std::uint32_t>(v[0]) | static_cast<std::uint32_t>(v[1]) << 8U |
           static_cast<std::uint32_t>(v[2]) << 16U | static_cast<std::uint32_t>(v[3]) << 24U;
  }
  return static_cast<std::uint32_t>(v[3]) | static_cast<std::uint32_t>(v[2]) << 8U |
         static_cast<std::uint32_t>(v[1]) << 16U | static_cast<std::uint32_t>(v[0]) << 24U;
}

bool JointFilter::evaluate(const SerializedPayload& payload, const FilterSampleInfo& /*info*/,
                           const GUID_t& /*reader_guid*/) const {
  const auto id = payload_joint_id(payload.data, payload.length);
  return !id || *id == joint_id_ || *id < 1 || *id > 4;
}

JointFilterFactory& JointFilterFactory::instance() {
  static JointFilterFactory factory;
  return factory;
}

ReturnCode_t JointFilterFactory::create_content_filter(
    const char* filter_class_name, const char* /*type_name*/,
    const eprosima::fastdds::dds::TopicDataType* /*data_type*/, const char* filter_expression,
    const ParameterSeq& filter_parameters, eprosima::fastdds::dds::IContentFilter*& filter_instance) {
  if (filter_class_name == nullptr || std::strcmp(filter_class_name, kJointFilterClass) != 0) {
    return ReturnCode_t::RETCODE_BAD_PARAMETER;
  }
  // nullptr: only the parameters change (set_expression_parameters); keep the expression.
  if (filter_expression != nullptr &&
      std::string_view(filter_expression) != kJointFilterExpression) {
    return ReturnCode_t::RETCODE_BAD_PARAMETER;
  }
  if (filter_parameters.length() != 1 || filter_parameters[0] == nullptr) {
    return ReturnCode_t::RETCODE_BAD_PARAMETER;
  }
  const std::string_view text(filter_parameters[0]);
  std::uint32_t joint_id = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), joint_id);
  if (ec != std::errc() || end != text.data() + text.size() || joint_id < 1 || joint_id > 4) {
    return ReturnCode_t::RETCODE_BAD_PARAMETER;
  }
  delete static_cast<JointFilter*>(filter_instance);  // an update replaces ours (or nullptr)
  filter_instance = new JointFilter(joint_id);
  return ReturnCode_t::RETCODE_OK;
}

ReturnCode_t JointFilterFactory::delete_content_filter(
    const char* filter_class_name, eprosima::fastdds::dds::IContentFilter* filter_instance) {
  if (filter_class_name == nullptr || std::strcmp(filter_class_name, kJointFilterClass) != 0) {
    return ReturnCode_t::RETCODE_BAD_PARAMETER;
  }
  delete static_cast<JointFilter*>(filter_instance);
  return ReturnCode_t::RETCODE_OK;
}

}  // namespace mrac::dds
