mrac_add_test(config_node_test SOURCES config_node_test.cpp DEPS mrac_config)
mrac_add_test(config_file_test SOURCES config_file_test.cpp DEPS mrac_config)
