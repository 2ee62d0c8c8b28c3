# Unit tests of libs/control: the maths of every law against the maths.
mrac_add_test(reference_model_test SOURCES reference_model_test.cpp DEPS mrac_control)
mrac_add_test(mrac_test SOURCES mrac_test.cpp DEPS mrac_control)
mrac_add_test(mrac_dr_test SOURCES mrac_dr_test.cpp DEPS mrac_control)
mrac_add_test(observer_backoff_test SOURCES observer_backoff_test.cpp DEPS mrac_control)
mrac_add_test(ultimate_gain_loop_test SOURCES ultimate_gain_loop_test.cpp DEPS mrac_control)
mrac_add_test(loop_guard_test SOURCES loop_guard_test.cpp DEPS mrac_control)
mrac_add_test(robust_adaptation_test SOURCES robust_adaptation_test.cpp DEPS mrac_control)
mrac_add_test(pid_test SOURCES pid_test.cpp DEPS mrac_control)
mrac_add_test(tde_ntsm_test SOURCES tde_ntsm_test.cpp DEPS mrac_control)
mrac_add_test(joint_law_test SOURCES joint_law_test.cpp DEPS mrac_control)
mrac_add_test(adapted_state_test SOURCES adapted_state_test.cpp DEPS mrac_control)
mrac_add_test(allocation_test SOURCES allocation_test.cpp DEPS mrac_control)
# Count C allocations too: calls to malloc/calloc/realloc from our objects go through
# __wrap_* in the test.
target_link_options(allocation_test PRIVATE "LINKER:--wrap=malloc,--wrap=calloc,--wrap=realloc")
mrac_add_benchmark(control_bench SOURCES control_bench.cpp DEPS mrac_control)
