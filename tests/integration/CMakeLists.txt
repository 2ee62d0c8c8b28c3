# Real processes on loopback. Each test takes its own DDS domain and ports, and stops
# every process it starts by PID within a bound.
mrac_add_executable(dds_peer SOURCES dds_peer.cpp DEPS mrac_service_dds)
mrac_add_test(dds_two_process_test SOURCES dds_two_process_test.cpp
  DEPS mrac_test_support LABELS integration TIMEOUT 90 RUN_SERIAL)

# One folder per component under test (planner/, tools/, arm_sim/, system/, ...).
file(GLOB MRAC_INTEGRATION_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir IN LISTS MRAC_INTEGRATION_DIRS)
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
