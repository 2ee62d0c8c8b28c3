# The node (input checks, sample path, law) is a library so that the allocation tests drive the
# same code in-process; main.cpp is the process around it.
add_library(mrac_joint_node STATIC joint_node.cpp input_checks.cpp state_file.cpp)
target_include_directories(mrac_joint_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mrac_joint_node
  PUBLIC mrac_service_dds mrac_control mrac_config_control mrac_config_arm mrac_config_warm_start
         mrac_rt
  PRIVATE mrac_warnings)
mrac_add_executable(mrac_joint OUTPUT mrac-joint SOURCES main.cpp DEPS mrac_joint_node)
