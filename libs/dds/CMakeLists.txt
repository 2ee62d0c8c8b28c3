# The only code that includes Fast DDS headers: participant from the loopback profile,
# named QoS presets, typed publishers and subscribers over the generated topic types.
mrac_add_library(dds
  SOURCES src/participant.cpp src/qos.cpp src/discovery.cpp src/joint_filter.cpp src/named_peers.cpp
          src/user_data_locator.cpp src/security.cpp
  DEPS mrac_common mrac_msgs fastrtps Threads::Threads)
