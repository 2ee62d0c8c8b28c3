# mrac-commission: joint identification, in process on the simulated arm or live over DDS in
# place of the joint controllers (docs/commissioning.md).
mrac_add_library(commission_output
  SOURCES commission_output.cpp
  DEPS mrac_ident mrac_control mrac_experiment_core)
target_include_directories(mrac_commission_output PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
mrac_add_executable(mrac_commission OUTPUT mrac-commission
  SOURCES main.cpp commission_node.cpp
  DEPS mrac_commission_output mrac_experiment_core mrac_config_arm mrac_config_control
       mrac_service_dds mrac_rt)
