# Issue 7: the gateway's CAN bus budget check, and zero allocations on the hot paths.
if(TARGET mrac_gateway)
  mrac_add_test(perf_bus_budget_test SOURCES bus_budget_test.cpp
    DEPS mrac_test_support LABELS integration TIMEOUT 120)
  if(TARGET perf_bus_budget_test)
    add_dependencies(perf_bus_budget_test mrac_gateway)
  endif()
endif()

# The joint controller's sample path, driven in-process with real DDS.
if(TARGET mrac_joint)
  set(joint_dir ${PROJECT_SOURCE_DIR}/services/joint_controller)
  mrac_add_test(perf_joint_alloc_test
    SOURCES joint_alloc_test.cpp alloc_counter.cpp ${joint_dir}/joint_node.cpp
            ${joint_dir}/input_checks.cpp
    DEPS mrac_test_support mrac_service_dds mrac_control mrac_config_control mrac_rt
    LABELS integration TIMEOUT 60)
  if(TARGET perf_joint_alloc_test)
    target_include_directories(perf_joint_alloc_test PRIVATE ${joint_dir})
  endif()
endif()

# Whole gateway cycles, driven in-process against the real mrac-arm-sim over CAN-ETH.
if(TARGET mrac_gateway AND TARGET mrac_arm_sim)
  set(gateway_dir ${PROJECT_SOURCE_DIR}/services/io_gateway)
  mrac_add_test(perf_gateway_alloc_test
    SOURCES gateway_alloc_test.cpp alloc_counter.cpp ${gateway_dir}/bus_master.cpp
            ${gateway_dir}/command_inbox.cpp ${gateway_dir}/gateway_node.cpp
    DEPS mrac_test_support mrac_service_dds mrac_can mrac_drive mrac_config_drive mrac_rt mrac_gateway_core
    LABELS integration TIMEOUT 120 RUN_SERIAL)
  if(TARGET perf_gateway_alloc_test)
    target_include_directories(perf_gateway_alloc_test PRIVATE ${gateway_dir})
    add_dependencies(perf_gateway_alloc_test mrac_arm_sim)
  endif()
endif()
