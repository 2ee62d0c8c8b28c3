#pragma once
/// The generated topic types and their topic names (the bare type names).
#include <mrac_msgs/ControllerStatusPubSubTypes.h>
#include <mrac_msgs/GatewayStatusPubSubTypes.h>
#include <mrac_msgs/JointCommandPubSubTypes.h>
#include <mrac_msgs/JointSetpointPubSubTypes.h>
#include <mrac_msgs/JointStatePubSubTypes.h>
#include <mrac_msgs/MotionRequestPubSubTypes.h>
#include <mrac_msgs/MotionResultPubSubTypes.h>
#include <mrac_msgs/SafetyCommandPubSubTypes.h>
#include <mrac_msgs/SafetyStatePubSubTypes.h>

namespace mrac::dds {

template <class T>
struct TopicTraits;

/// `kExclusiveOwnership`: every writer and reader of the topic uses EXCLUSIVE ownership (DDS
/// makes ownership a topic property: a SHARED reader would not match an EXCLUSIVE writer), so a
/// reader gets each instance (joint_id) from its strongest alive writer only (hot standby,
/// docs/topics.md).
#define MRAC_DDS_TOPIC_OWNED(Type, exclusive)              \
  template <>                                              \
  struct TopicTraits<mrac::msg::Type> {                    \
    using PubSubType = mrac::msg::Type##PubSubType;        \
    static constexpr const char* kName = #Type;            \
    static constexpr bool kExclusiveOwnership = exclusive; \
  }
#define MRAC_DDS_TOPIC(Type) MRAC_DDS_TOPIC_OWNED(Type, false)

MRAC_DDS_TOPIC(JointState);
MRAC_DDS_TOPIC_OWNED(JointCommand, true);
MRAC_DDS_TOPIC(JointSetpoint);
MRAC_DDS_TOPIC(ControllerStatus);
MRAC_DDS_TOPIC(SafetyState);
MRAC_DDS_TOPIC(MotionRequest);
MRAC_DDS_TOPIC(MotionResult);
MRAC_DDS_TOPIC(SafetyCommand);
MRAC_DDS_TOPIC(GatewayStatus);

#undef MRAC_DDS_TOPIC
#undef MRAC_DDS_TOPIC_OWNED

}  // namespace mrac::dds
