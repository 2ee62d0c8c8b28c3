mrac_add_executable(mrac_joint OUTPUT mrac-joint
  SOURCES main.cpp joint_node.cpp input_checks.cpp
  DEPS mrac_service_dds mrac_control mrac_config_control mrac_config_arm mrac_rt)
