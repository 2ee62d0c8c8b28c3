# mrac-planner against an in-test fake gateway and supervisor over real DDS on loopback.
if(TARGET mrac_planner AND TARGET mrac_service_dds)
  mrac_add_test(planner_integration_test SOURCES planner_integration_test.cpp
    DEPS mrac_test_support mrac_service_dds LABELS integration TIMEOUT 120)
  if(TARGET planner_integration_test)
    add_dependencies(planner_integration_test mrac_planner)
  endif()
endif()
