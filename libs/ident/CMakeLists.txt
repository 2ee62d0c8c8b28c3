# Joint identification for commissioning (docs/commissioning.md): the bounded excitation generator and the
# least-squares estimator of each joint's model. Pure: Eigen and mrac_common only, no I/O, no
# clock (time comes in as an argument), no allocation in the per-cycle calls.
mrac_add_library(ident
  SOURCES src/excitation.cpp src/arx_fit.cpp src/multi_step.cpp src/joint_estimator.cpp
          src/joint_commissioner.cpp
  DEPS mrac_common Eigen3::Eigen)
