# mrac-ros2-bridge: our JointState as ROS 2's sensor_msgs/JointState on rt/joint_states.
if(TARGET mrac_service_dds AND TARGET mrac_ros2_msgs)
  mrac_add_executable(mrac_ros2_bridge OUTPUT mrac-ros2-bridge
    SOURCES main.cpp joint_state_bridge.cpp
    DEPS mrac_service_dds mrac_ros2_msgs)
endif()
