# A ROS 2 package (colcon build in a ROS 2 workspace), not part of the mrac-arm build: the
# interface files that let `ros2 topic echo /mrac/joint_states` decode mrac-ros2-bridge's samples.
cmake_minimum_required(VERSION 3.8)
project(mrac_msgs)
find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
rosidl_generate_interfaces(${PROJECT_NAME} "msg/JointState.msg" "msg/MotionRequest.msg")
ament_package()
