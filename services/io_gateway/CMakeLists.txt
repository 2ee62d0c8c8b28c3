mrac_add_executable(mrac_gateway OUTPUT mrac-gateway
  SOURCES main.cpp bus_master.cpp command_inbox.cpp gateway_node.cpp
  DEPS mrac_service_dds mrac_can mrac_drive mrac_config_drive mrac_rt mrac_gateway_core)
