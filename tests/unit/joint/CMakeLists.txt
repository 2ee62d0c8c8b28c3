mrac_add_test(input_checks_test SOURCES input_checks_test.cpp DEPS mrac_joint_node LABELS unit)
