# The gateway's CAN bus budget check (docs/performance.md), and zero allocations on the hot paths.
mrac_add_test(perf_bus_budget_test SOURCES bus_budget_test.cpp
  DEPS mrac_test_support LABELS perf TIMEOUT 120)
add_dependencies(perf_bus_budget_test mrac_gateway)

# The joint controller's sample path, driven in-process with real DDS.
mrac_add_test(perf_joint_alloc_test SOURCES joint_alloc_test.cpp alloc_counter.cpp
  DEPS mrac_test_support mrac_joint_node LABELS perf TIMEOUT 60)

# Whole gateway cycles, driven in-process against the real mrac-arm-sim over CAN-ETH.
mrac_add_test(perf_gateway_alloc_test SOURCES gateway_alloc_test.cpp alloc_counter.cpp
  DEPS mrac_test_support mrac_gateway_node LABELS perf TIMEOUT 120 RUN_SERIAL)
add_dependencies(perf_gateway_alloc_test mrac_arm_sim)
