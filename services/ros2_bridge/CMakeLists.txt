# mrac-ros2-bridge: our JointState under ROS 2's conventions (rt/joint_states, rt/mrac/...).
add_library(mrac_ros2_bridge_core STATIC joint_state_bridge.cpp)
target_include_directories(mrac_ros2_bridge_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mrac_ros2_bridge_core PUBLIC mrac_msgs mrac_ros2_msgs PRIVATE mrac_warnings)
mrac_add_executable(mrac_ros2_bridge OUTPUT mrac-ros2-bridge
  SOURCES main.cpp DEPS mrac_ros2_bridge_core mrac_service_dds)
