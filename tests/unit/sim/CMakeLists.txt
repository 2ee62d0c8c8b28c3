mrac_add_test(arm_dynamics_test SOURCES arm_dynamics_test.cpp DEPS mrac_sim mrac_config_arm)
mrac_add_test(arm_test SOURCES arm_test.cpp DEPS mrac_sim mrac_config_arm mrac_test_alloc_counter)
mrac_add_test(arm_effects_test SOURCES arm_effects_test.cpp
  DEPS mrac_sim mrac_config_arm mrac_test_alloc_counter)

mrac_add_benchmark(sim_bench SOURCES sim_bench.cpp DEPS mrac_sim mrac_config_arm)
