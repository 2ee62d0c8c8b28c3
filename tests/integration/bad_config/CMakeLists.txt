# Bad configuration and arguments (issue 6): each service refuses them before touching the bus.
mrac_add_test(bad_config_test SOURCES bad_config_test.cpp
  DEPS mrac_test_support LABELS integration fault TIMEOUT 300 RUN_SERIAL)

