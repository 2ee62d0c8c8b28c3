# The safety state machine and its vocabulary (pure: no I/O, time as an argument).
mrac_add_library(safety SOURCES src/safety_types.cpp src/supervisor.cpp DEPS mrac_common mrac_wire)
