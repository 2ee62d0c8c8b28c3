# mrac-arm-sim: the reference arm behind four simulated CiA 402 drives (docs/can-protocol.md).
# The pure per-cycle core is its own library so that tests drive it without a bus.
add_library(mrac_arm_sim_core STATIC arm_sim_core.cpp)
target_include_directories(mrac_arm_sim_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mrac_arm_sim_core PUBLIC mrac_sim mrac_drive_sim PRIVATE mrac_warnings)

mrac_add_executable(mrac_arm_sim OUTPUT mrac-arm-sim
  SOURCES main.cpp arm_sim_node.cpp
  DEPS mrac_arm_sim_core mrac_service mrac_sim mrac_drive_sim mrac_can mrac_config_arm
       mrac_config_drive mrac_rt)
