# The simulated 4-DOF reference arm: rigid-body dynamics, motors, gears, friction, brakes,
# encoders (docs/arm.md). Pure: Eigen, mrac_common and the wire vocabulary only, no I/O.
mrac_add_library(sim
  SOURCES src/arm_dynamics.cpp src/arm.cpp src/linearised_joint_model.cpp
  DEPS mrac_common mrac_wire Eigen3::Eigen)
