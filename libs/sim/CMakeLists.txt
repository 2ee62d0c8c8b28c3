# The simulated 4-DOF reference arm: rigid-body dynamics, motors, gears, friction, brakes,
# encoders (docs/arm.md). Pure: Eigen and mrac_common only, no I/O.
mrac_add_library(sim
  SOURCES src/arm_dynamics.cpp src/arm.cpp src/linearised_joint_model.cpp
  DEPS mrac_common Eigen3::Eigen)
