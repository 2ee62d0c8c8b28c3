# mrac-launch: starts the processes of a launch file (deploy/launch/*.yaml) as its direct
# children, restarts the ones that may be restarted, and stops them all by PID.
mrac_add_executable(mrac_launcher OUTPUT mrac-launch
  SOURCES main.cpp launcher.cpp spawn.cpp host_share.cpp
  DEPS mrac_service mrac_launch mrac_dds_shm)
