# One simulated run of the paper's experiment (docs/experiment.md): a control law on the simulated arm,
# quantised exactly as the distributed system's wire; and the in-process commissioning of the
# simulated arm (docs/commissioning.md). Pure: no files, no clocks, no logging.
# The target is mrac_experiment_core because mrac_experiment is the executable.
mrac_add_library(experiment_core
  SOURCES src/run_loop.cpp src/run_summary.cpp src/run_format.cpp src/zn_tuning.cpp
          src/commissioning.cpp
  DEPS mrac_control mrac_sim mrac_ident)
