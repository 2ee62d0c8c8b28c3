# mrac-arm-sim as a real process on CAN-ETH over loopback, driven by a plain test client
# (libs/can + libs/drive codecs, not the gateway); the core alone in tests/unit/arm_sim/.
mrac_add_executable(arm_sim_client SOURCES arm_sim_client.cpp DEPS mrac_can mrac_drive mrac_service)
# deploy/canopen/*.eds against the simulated drives' SDO answers (docs/can-protocol.md).
mrac_add_test(eds_test SOURCES eds_test.cpp
  DEPS mrac_arm_sim_core mrac_config_arm mrac_config_drive mrac_test_support
  LABELS unit interop)
mrac_add_test(arm_sim_integration_test SOURCES arm_sim_integration_test.cpp
  DEPS mrac_test_support mrac_sim mrac_config_arm mrac_can
  LABELS integration TIMEOUT 180 RUN_SERIAL)
add_dependencies(arm_sim_integration_test mrac_arm_sim arm_sim_client)
