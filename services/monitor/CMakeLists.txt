# mrac-monitor: a live terminal view of every joint, the safety state and the gateway,
# discovered purely through DDS; --once prints one snapshot for scripts.
mrac_add_executable(mrac_monitor OUTPUT mrac-monitor
  SOURCES main.cpp monitor.cpp view.cpp
  DEPS mrac_service_dds)
