# Bad configuration and arguments (issue 6): each service refuses them before touching the bus.
mrac_add_test(bad_config_test SOURCES bad_config_test.cpp
  DEPS mrac_test_support LABELS integration fault TIMEOUT 300 RUN_SERIAL)


# Input that crashed, hung or lied (issue 11, items 8-10): NaN/inf options, too few joints,
# config files that are directories, FIFOs or hold complex or duplicate keys.
mrac_add_test(bad_input_test SOURCES bad_input_test.cpp
  DEPS mrac_test_support LABELS integration fault TIMEOUT 600 RUN_SERIAL)
