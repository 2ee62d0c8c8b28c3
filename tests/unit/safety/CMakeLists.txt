mrac_add_test(supervisor_test SOURCES supervisor_test.cpp DEPS mrac_safety)
