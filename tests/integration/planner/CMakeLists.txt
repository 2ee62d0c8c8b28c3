# mrac-planner against an in-test fake gateway and supervisor over real DDS on loopback.
mrac_add_test(planner_integration_test SOURCES planner_integration_test.cpp
  DEPS mrac_test_support mrac_service_dds LABELS integration TIMEOUT 120)
add_dependencies(planner_integration_test mrac_planner)
