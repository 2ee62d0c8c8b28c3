mrac_add_test(text_test SOURCES text_test.cpp DEPS mrac_common)
mrac_add_test(units_test SOURCES units_test.cpp DEPS mrac_common)
