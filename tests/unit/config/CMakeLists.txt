# Unit tests of libs/config: the checked YAML reader, and every config struct built from it
# (arm, drive, control) with its error messages.
mrac_add_test(config_node_test SOURCES config_node_test.cpp DEPS mrac_config)
mrac_add_test(config_file_test SOURCES config_file_test.cpp DEPS mrac_config)
mrac_add_test(arm_config_test SOURCES arm_config_test.cpp DEPS mrac_config_arm)
target_include_directories(arm_config_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../sim)
mrac_add_test(drive_config_test SOURCES drive_config_test.cpp DEPS mrac_config_drive)
mrac_add_test(control_config_test SOURCES control_config_test.cpp DEPS mrac_config_control)
mrac_add_test(warm_start_test SOURCES warm_start_test.cpp DEPS mrac_config_warm_start)
