# Unit tests of libs/ident: the excitation's bounds, the estimator against known linear plants,
# and (with libs/experiment) the accuracy of the in-process commissioning on the calibrated arm.
mrac_add_test(excitation_test SOURCES excitation_test.cpp DEPS mrac_ident)
mrac_add_test(joint_estimator_test SOURCES joint_estimator_test.cpp DEPS mrac_ident)
mrac_add_test(commissioning_test SOURCES commissioning_test.cpp
  DEPS mrac_experiment_core mrac_config_arm mrac_sim)
mrac_add_test(commission_output_test SOURCES commission_output_test.cpp
  DEPS mrac_commission_output mrac_config_control)
mrac_add_test(commissioner_allocation_test SOURCES commissioner_allocation_test.cpp DEPS mrac_ident)
mrac_add_test(joint_commissioner_test SOURCES joint_commissioner_test.cpp DEPS mrac_ident)
