# Unit tests of mrac-arm-sim's pure core (services/arm_sim): the simulated drives on the arm
# frame by frame, the burst counting and the SYNC timeout, with no process and no socket.
mrac_add_test(arm_sim_core_test SOURCES arm_sim_core_test.cpp
  DEPS mrac_arm_sim_core mrac_config_arm mrac_config_drive mrac_test_alloc_counter)
mrac_add_test(count_bursts_test SOURCES count_bursts_test.cpp DEPS mrac_arm_sim_core)
mrac_add_test(sync_timeout_test SOURCES sync_timeout_test.cpp DEPS mrac_arm_sim_core)
