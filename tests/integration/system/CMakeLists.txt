# The whole distributed system on loopback, started by mrac-launch (docs/architecture.md).
add_library(mrac_system_test_support STATIC system_run.cpp)
target_include_directories(mrac_system_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(mrac_system_test_support PRIVATE
  MRAC_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MRAC_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
target_link_libraries(mrac_system_test_support PUBLIC mrac_test_support PRIVATE mrac_warnings)
mrac_add_test(system_test SOURCES system_test.cpp
  DEPS mrac_system_test_support mrac_common LABELS integration system TIMEOUT 300 RUN_SERIAL)
mrac_add_test(lockstep_secure_test SOURCES lockstep_secure_test.cpp
  DEPS mrac_system_test_support mrac_common LABELS integration security system TIMEOUT 300
  RUN_SERIAL)
target_include_directories(lockstep_secure_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration/security)
