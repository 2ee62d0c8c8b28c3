# mrac-experiment: every law on the simulated arm in one process, beside the paper's tables.
mrac_add_executable(mrac_experiment OUTPUT mrac-experiment
  SOURCES main.cpp scenario.cpp rms_table.cpp commission_step.cpp ultimate_gain_handoff.cpp
          adaptation_variants.cpp
          adaptation_scenarios.cpp random_arm.cpp montecarlo.cpp montecarlo_report.cpp
          montecarlo_feasibility.cpp montecarlo_onset.cpp
  DEPS mrac_experiment_core mrac_control mrac_sim mrac_config_control mrac_config_arm mrac_service
    Threads::Threads)

mrac_add_executable(mrac_zn_tune OUTPUT mrac-zn-tune
  SOURCES zn_tune_main.cpp
  DEPS mrac_experiment_core mrac_control mrac_sim mrac_config_arm mrac_service)

mrac_add_executable(mrac_calibrate OUTPUT mrac-calibrate
  SOURCES calibrate_main.cpp scenario.cpp
  DEPS mrac_experiment_core mrac_control mrac_sim mrac_config_control mrac_config_arm mrac_service)
