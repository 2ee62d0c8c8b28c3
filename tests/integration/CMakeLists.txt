# Real processes on loopback. Each test takes its own DDS domain and ports, and stops
# every process it starts by PID within a bound.
if(TARGET mrac_service_dds)
  mrac_add_executable(dds_peer SOURCES dds_peer.cpp DEPS mrac_service_dds)
  mrac_add_test(dds_two_process_test SOURCES dds_two_process_test.cpp
    DEPS mrac_test_support LABELS integration TIMEOUT 90 RUN_SERIAL)
endif()
add_subdirectory(planner)
add_subdirectory(tools)
