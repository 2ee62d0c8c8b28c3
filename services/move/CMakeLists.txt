# mrac-move: publishes one SafetyCommand (--stop, --reset) or MotionRequest (--goal, --sine,
# --hold), waits for a subscriber to match and acknowledge it, and exits.
mrac_add_executable(mrac_move OUTPUT mrac-move
  SOURCES main.cpp move_client.cpp
  DEPS mrac_service_dds mrac_launch)
