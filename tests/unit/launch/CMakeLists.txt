mrac_add_test(launch_file_test SOURCES launch_file_test.cpp DEPS mrac_launch)
mrac_add_test(operator_args_test SOURCES operator_args_test.cpp DEPS mrac_launch)
mrac_add_test(run_summary_test SOURCES run_summary_test.cpp DEPS mrac_launch)
mrac_add_test(deployment_test SOURCES deployment_test.cpp DEPS mrac_launch)
