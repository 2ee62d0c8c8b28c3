# mrac-gateway as a real process with mrac-arm-sim on CAN-ETH over loopback, before any
# controller is there (the rest of the system in tests/integration/system/).
mrac_add_test(gateway_wait_test SOURCES gateway_wait_test.cpp
  DEPS mrac_test_support mrac_common LABELS integration TIMEOUT 120)
add_dependencies(gateway_wait_test mrac_gateway mrac_arm_sim)
