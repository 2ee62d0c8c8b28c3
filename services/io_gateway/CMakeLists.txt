# The node (bus master, command inbox, cycle) is a library so that the allocation tests drive
# the same code in-process; main.cpp is the process around it.
add_library(mrac_gateway_node STATIC bus_master.cpp command_inbox.cpp drive_change_log.cpp
  gateway_node.cpp)
target_include_directories(mrac_gateway_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mrac_gateway_node
  PUBLIC mrac_service_dds mrac_can mrac_drive mrac_config_drive mrac_rt mrac_gateway_core
  PRIVATE mrac_warnings)
mrac_add_executable(mrac_gateway OUTPUT mrac-gateway SOURCES main.cpp DEPS mrac_gateway_node)
