mrac_add_test(safety_gate_test SOURCES safety_gate_test.cpp DEPS mrac_gateway_core LABELS unit)
mrac_add_test(parameter_audit_test SOURCES parameter_audit_test.cpp
  DEPS mrac_gateway_core mrac_drive_sim LABELS unit)
mrac_add_test(stop_policy_test SOURCES stop_policy_test.cpp DEPS mrac_gateway_core LABELS unit)
mrac_add_test(command_inbox_test SOURCES command_inbox_test.cpp DEPS mrac_gateway_node
  LABELS unit standby)
