# mrac-experiment's Monte-Carlo scenario end to end (docs/experiment.md): a small N, the JSON's shape and
# finiteness checked by check_montecarlo_json.py.
mrac_add_test(montecarlo_test SOURCES montecarlo_test.cpp
  DEPS mrac_test_support LABELS integration TIMEOUT 180)
target_compile_definitions(montecarlo_test PRIVATE
  MRAC_CHECKER="${CMAKE_CURRENT_SOURCE_DIR}/check_montecarlo_json.py")
add_dependencies(montecarlo_test mrac_experiment)
