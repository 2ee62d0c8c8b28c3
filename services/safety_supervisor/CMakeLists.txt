mrac_add_executable(mrac_supervisor OUTPUT mrac-supervisor
  SOURCES main.cpp supervisor_node.cpp
  DEPS mrac_service_dds mrac_safety mrac_config_arm mrac_rt)
