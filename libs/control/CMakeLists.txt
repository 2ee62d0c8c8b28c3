# The control laws: reference model, MRAC, MRAC with disturbance rejection, PID, TDE-NTSM.
# Pure and allocation-free in step(): Eigen fixed-size types only, no I/O, no logging.
mrac_add_library(control
  SOURCES
    src/types.cpp
    src/reference_model.cpp
    src/adaptive_gains.cpp
    src/mrac.cpp
    src/disturbance_observer.cpp
    src/observer_backoff.cpp
    src/loop_guard.cpp
    src/noise_dead_zone.cpp
    src/confidence_bounds.cpp
    src/ultimate_gain_loop.cpp
    src/mrac_dr.cpp
    src/pid.cpp
    src/tde_ntsm.cpp
    src/joint_law.cpp
    src/adapted_state.cpp
  DEPS mrac_common mrac_wire Eigen3::Eigen)
