# mrac-ipc-baseline: the raw IPC limit of this machine (docs/performance.md), a two-process ping-pong.
mrac_add_executable(mrac_ipc_baseline OUTPUT mrac-ipc-baseline
  SOURCES main.cpp uds_ping_pong.cpp dds_ping_pong.cpp
  DEPS mrac_service_dds mrac_rt)
