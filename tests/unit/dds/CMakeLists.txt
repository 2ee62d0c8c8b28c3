mrac_add_test(participant_test SOURCES participant_test.cpp DEPS mrac_dds LABELS unit TIMEOUT 60)
mrac_add_test(qos_test SOURCES qos_test.cpp DEPS mrac_dds)
mrac_add_test(joint_filter_test SOURCES joint_filter_test.cpp DEPS mrac_dds LABELS unit TIMEOUT 60)
mrac_add_test(partition_test SOURCES partition_test.cpp DEPS mrac_dds LABELS unit TIMEOUT 60)
