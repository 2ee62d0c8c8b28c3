mrac_add_test(input_checks_test SOURCES input_checks_test.cpp DEPS mrac_joint_node LABELS unit)
# The node's lock-step re-sends, with real DDS in the test process.
mrac_add_test(joint_node_resend_test SOURCES joint_node_resend_test.cpp
  DEPS mrac_joint_node mrac_test_support LABELS dds TIMEOUT 60)
