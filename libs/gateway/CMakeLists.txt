# The gateway's stop policy, pure: which SafetyState counts, when a stop is latched and what
# lifts it. No DDS, no sockets; time comes in as an argument.
mrac_add_library(gateway_core SOURCES src/safety_gate.cpp src/parameter_audit.cpp src/stop_policy.cpp
  DEPS mrac_common mrac_safety mrac_drive mrac_wire)
