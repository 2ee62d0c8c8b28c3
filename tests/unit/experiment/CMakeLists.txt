# Unit tests of libs/experiment: the loop's quantisation and timing against hand-computed values,
# the output formats' fields. The whole-run benchmark times one 40 s run per law.
mrac_add_test(run_loop_test SOURCES run_loop_test.cpp DEPS mrac_experiment_core mrac_config_arm)
mrac_add_test(run_format_test SOURCES run_format_test.cpp DEPS mrac_experiment_core)
mrac_add_test(zn_tuning_test SOURCES zn_tuning_test.cpp DEPS mrac_experiment_core mrac_config_arm)
mrac_add_benchmark(experiment_bench SOURCES experiment_bench.cpp
  DEPS mrac_experiment_core mrac_config_arm mrac_config_control)

# The Monte-Carlo's random arms (services/experiment/random_arm.cpp, docs/experiment.md).
mrac_add_test(random_arm_test SOURCES random_arm_test.cpp
  ${PROJECT_SOURCE_DIR}/services/experiment/random_arm.cpp
  ${PROJECT_SOURCE_DIR}/services/experiment/adaptation_variants.cpp
  DEPS mrac_experiment_core mrac_config_arm)
target_include_directories(random_arm_test PRIVATE ${PROJECT_SOURCE_DIR}/services/experiment)
target_compile_definitions(random_arm_test PRIVATE MRAC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The Monte-Carlo's feasibility check and divergence onsets (services/experiment/montecarlo_*).
mrac_add_test(montecarlo_feasibility_test SOURCES montecarlo_feasibility_test.cpp
  ${PROJECT_SOURCE_DIR}/services/experiment/montecarlo_feasibility.cpp
  DEPS mrac_experiment_core mrac_config_arm)
target_include_directories(montecarlo_feasibility_test PRIVATE
  ${PROJECT_SOURCE_DIR}/services/experiment)
mrac_add_test(montecarlo_onset_test SOURCES montecarlo_onset_test.cpp
  ${PROJECT_SOURCE_DIR}/services/experiment/montecarlo_onset.cpp DEPS mrac_experiment_core)
target_include_directories(montecarlo_onset_test PRIVATE ${PROJECT_SOURCE_DIR}/services/experiment)
