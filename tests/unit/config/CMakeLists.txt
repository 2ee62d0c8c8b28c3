mrac_add_test(config_node_test SOURCES config_node_test.cpp DEPS mrac_config)
