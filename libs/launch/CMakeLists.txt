# Pure parts of the operator tools: the launch-file model and its checked YAML loader,
# ${var} substitution, operator argument checks (trajectory, goals), the run summary, and the
# deployment (hosts, addresses, discovery) with the per-process DDS profiles made from it.
# No processes, no signals, no DDS: services/launcher and services/move do that.
mrac_add_library(launch
  SOURCES src/variables.cpp src/operator_args.cpp src/launch_file.cpp src/run_summary.cpp
          src/deployment.cpp src/host_profile.cpp
  DEPS mrac_common mrac_config mrac_wire
  PRIVATE_DEPS fmt::fmt)
