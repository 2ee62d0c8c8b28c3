# Unit tests of libs/experiment: the loop's quantisation and timing against hand-computed values,
# the output formats' fields. The whole-run benchmark times one 40 s run per law.
if(TARGET mrac_experiment_core)
  mrac_add_test(run_loop_test SOURCES run_loop_test.cpp DEPS mrac_experiment_core mrac_config_arm)
  mrac_add_test(run_format_test SOURCES run_format_test.cpp DEPS mrac_experiment_core)
  mrac_add_test(zn_tuning_test SOURCES zn_tuning_test.cpp DEPS mrac_experiment_core mrac_config_arm)
  mrac_add_benchmark(experiment_bench SOURCES experiment_bench.cpp
    DEPS mrac_experiment_core mrac_config_arm mrac_config_control)
  if(TARGET experiment_bench)
    target_compile_definitions(experiment_bench PRIVATE MRAC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
endif()
