# Trajectories for the planner: the paper's sinusoid, hold, synchronised point-to-point moves
# and controlled stops. Pure: mrac_common only, no I/O, allocation-free after construction.
mrac_add_library(planning
  SOURCES src/sine.cpp src/controlled_stop.cpp src/synchronised_move.cpp src/goal_check.cpp
          src/planner.cpp
  DEPS mrac_common mrac_wire)
