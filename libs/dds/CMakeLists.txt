# The only code that includes Fast DDS headers: participant from the loopback profile,
# named QoS presets, typed publishers and subscribers over the generated topic types.
mrac_add_library(dds
  SOURCES src/participant.cpp src/qos.cpp src/discovery.cpp src/joint_filter.cpp src/named_peers.cpp
          src/user_data_locator.cpp src/security.cpp
  DEPS mrac_common mrac_msgs fastrtps Threads::Threads)

# Fast DDS's /dev/shm files of dead participants (no Fast DDS headers: the launcher and the
# test harness link this without a participant).
add_library(mrac_dds_shm STATIC src/shm_segments.cpp)
target_include_directories(mrac_dds_shm PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mrac_dds_shm PUBLIC mrac_common PRIVATE mrac_warnings)
set_target_properties(mrac_dds_shm PROPERTIES POSITION_INDEPENDENT_CODE ON)
