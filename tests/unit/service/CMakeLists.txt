# The shared command-line pieces of every executable (services/common).
mrac_add_test(cli_checks_test SOURCES cli_checks_test.cpp DEPS mrac_service)
mrac_add_test(guarded_main_test SOURCES guarded_main_test.cpp DEPS mrac_service)
mrac_add_test(run_main_test SOURCES run_main_test.cpp DEPS mrac_service)
mrac_add_test(stop_wait_test SOURCES stop_wait_test.cpp DEPS mrac_service)
