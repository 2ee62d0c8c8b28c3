# Periodic loops on absolute time, cycle statistics, and the real-time process options.
mrac_add_library(rt SOURCES src/periodic_clock.cpp src/rt_options.cpp src/latency_stats.cpp src/wake_signal.cpp
  DEPS mrac_common Threads::Threads)
