# mrac-arm-sim as a real process on CAN-ETH over loopback, driven by a plain test client
# (libs/can + libs/drive codecs, not the gateway); the core alone in arm_sim_core_test.
if(TARGET mrac_arm_sim AND TARGET mrac_arm_sim_core)
  mrac_add_executable(arm_sim_client SOURCES arm_sim_client.cpp DEPS mrac_can mrac_drive mrac_service)
  mrac_add_test(arm_sim_core_test SOURCES arm_sim_core_test.cpp
    DEPS mrac_arm_sim_core mrac_config_arm mrac_config_drive)
  # deploy/canopen/*.eds against the simulated drives' SDO answers (issue 16).
  mrac_add_test(eds_test SOURCES eds_test.cpp
    DEPS mrac_arm_sim_core mrac_config_arm mrac_config_drive mrac_test_support
    LABELS unit interop)
  mrac_add_test(count_bursts_test SOURCES count_bursts_test.cpp DEPS mrac_arm_sim_core)
  mrac_add_test(arm_sim_integration_test SOURCES arm_sim_integration_test.cpp
    DEPS mrac_test_support mrac_sim mrac_config_arm mrac_can
    LABELS integration TIMEOUT 180 RUN_SERIAL)
  if(TARGET arm_sim_integration_test)
    add_dependencies(arm_sim_integration_test mrac_arm_sim arm_sim_client)
  endif()
endif()
