# Topic types. fastddsgen runs at build time; generated code never enters the source tree.
file(GLOB MRAC_IDLS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.idl)
mrac_generate_idl(mrac_msgs IDLS ${MRAC_IDLS})
# The numbers the topics carry (drive states, flag bits, safety ids, joint count, voltage
# range): header only, no Fast DDS, so that pure libraries use them too.
add_library(mrac_wire INTERFACE)
target_include_directories(mrac_wire INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mrac_msgs PUBLIC mrac_wire)
# ROS 2 wire types that mrac-ros2-bridge publishes (idl/ros2/, rosidl's DDS names).
mrac_generate_idl(mrac_ros2_msgs IDLS ${CMAKE_CURRENT_SOURCE_DIR}/ros2/sensor_msgs_JointState.idl
  ${CMAKE_CURRENT_SOURCE_DIR}/ros2/mrac_msgs_dds.idl)
