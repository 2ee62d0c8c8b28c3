# Faults and bad input (docs/safety.md): real processes on loopback, killed, stopped and fed bad data.
# Every test carries the label `fault`; tools/fault_report.sh runs them and tabulates the
# FAULT_MEASURE lines they print.
add_library(mrac_fault_test_support STATIC fault_run.cpp)
target_include_directories(mrac_fault_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(mrac_fault_test_support PRIVATE
  MRAC_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MRAC_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
target_link_libraries(mrac_fault_test_support PUBLIC mrac_test_support
  PRIVATE mrac_system_test_support mrac_dds_shm mrac_warnings)

mrac_add_test(process_kill_test SOURCES process_kill_test.cpp
  DEPS mrac_fault_test_support mrac_common LABELS fault fault_system TIMEOUT 300 RUN_SERIAL)
mrac_add_test(restart_test SOURCES restart_test.cpp
  DEPS mrac_fault_test_support mrac_common LABELS fault fault_system TIMEOUT 300 RUN_SERIAL)
mrac_add_test(bad_bus_test SOURCES bad_bus_test.cpp
  DEPS mrac_fault_test_support mrac_common LABELS fault fault_system TIMEOUT 300 RUN_SERIAL)
mrac_add_test(caneth_probe_test SOURCES caneth_probe_test.cpp
  DEPS mrac_fault_test_support mrac_common mrac_can mrac_drive
  LABELS fault fault_system TIMEOUT 300 RUN_SERIAL)

# The bad-data publisher (a copy of tools_topic_pub's approach, one bad case at a time).
mrac_add_executable(fault_pub SOURCES fault_pub.cpp DEPS mrac_service_dds)
mrac_add_test(bad_data_test SOURCES bad_data_test.cpp
  DEPS mrac_fault_test_support mrac_common LABELS fault fault_system TIMEOUT 300 RUN_SERIAL)
add_dependencies(bad_data_test fault_pub)

# Spoofed SafetyState, strangers' and impostors' commands, restarts that must keep a stop.
mrac_add_test(safety_probe_test SOURCES safety_probe_test.cpp
  DEPS mrac_fault_test_support mrac_common LABELS fault fault_system TIMEOUT 300 RUN_SERIAL)
add_dependencies(safety_probe_test fault_pub)

# The recorder and the planner killed, stopped and restarted.
mrac_add_test(recorder_fault_test SOURCES recorder_fault_test.cpp
  DEPS mrac_fault_test_support mrac_system_test_support mrac_common
  LABELS fault fault_system TIMEOUT 300 RUN_SERIAL)
mrac_add_test(planner_restart_test SOURCES planner_restart_test.cpp
  DEPS mrac_fault_test_support mrac_common LABELS fault fault_system TIMEOUT 300 RUN_SERIAL)

# Hot standby (docs/safety.md): a joint's primary controller killed or stopped, its backup
# takes over.
mrac_add_test(standby_test SOURCES standby_test.cpp
  DEPS mrac_fault_test_support mrac_common
  LABELS fault fault_system standby TIMEOUT 300 RUN_SERIAL)

# Warm start of the adaptation, bad warm-start files, and a killed standby primary that rejoins
# (restarted, warm from its backup's state, synchronised, then bumpless takeover).
mrac_add_test(standby_rejoin_test SOURCES standby_rejoin_test.cpp
  DEPS mrac_fault_test_support mrac_common
  LABELS fault fault_system standby TIMEOUT 400 RUN_SERIAL)
