# The system over network namespaces, one per host (docs/deployment.md). Needs CAP_NET_ADMIN: without it
# every case skips with the reason. Label multihost; run one at a time (RUN_SERIAL).
add_library(mrac_multihost_test_support STATIC netns_lab.cpp multihost_run.cpp)
target_include_directories(mrac_multihost_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(mrac_multihost_test_support PRIVATE
  MRAC_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MRAC_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
target_link_libraries(mrac_multihost_test_support PUBLIC mrac_test_support mrac_launch
  PRIVATE mrac_warnings)
mrac_add_test(multihost_exactly_once_test SOURCES exactly_once_test.cpp
  DEPS mrac_multihost_test_support LABELS integration multihost TIMEOUT 120 RUN_SERIAL)
mrac_add_test(multihost_test SOURCES multihost_test.cpp
  DEPS mrac_multihost_test_support mrac_system_test_support mrac_common LABELS integration multihost TIMEOUT 300 RUN_SERIAL)
mrac_add_executable(discovery_probe SOURCES discovery_probe.cpp DEPS mrac_service_dds)
mrac_add_test(multihost_discovery_test SOURCES discovery_test.cpp
  DEPS mrac_multihost_test_support mrac_system_test_support mrac_common
  LABELS integration multihost TIMEOUT 240 RUN_SERIAL)
mrac_add_test(multihost_deployment_cli_test SOURCES deployment_cli_test.cpp
  DEPS mrac_test_support LABELS integration multihost tools TIMEOUT 60)
# Hot standby across hosts (docs/safety.md): the primary's host link cut, its backup on another host.
mrac_add_test(multihost_standby_test SOURCES standby_multihost_test.cpp
  DEPS mrac_multihost_test_support mrac_system_test_support mrac_common
  LABELS integration multihost standby TIMEOUT 300 RUN_SERIAL)
# The 3-host deployment under DDS Security (docs/security.md): signed, every role its identity.
mrac_add_test(multihost_secure_test SOURCES secure_multihost_test.cpp
  DEPS mrac_multihost_test_support mrac_system_test_support mrac_common
  LABELS integration multihost security TIMEOUT 300 RUN_SERIAL)
target_include_directories(multihost_secure_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration/security)
