# Fast DDS's shared-memory files: those of a SIGKILLed participant are removed (by the launcher
# and the fault-test harness), those of live participants never (docs/performance.md).
mrac_add_test(shm_clean_test SOURCES shm_clean_test.cpp
  DEPS mrac_test_support mrac_dds_shm LABELS integration shm TIMEOUT 120)
add_dependencies(shm_clean_test dds_peer mrac_launcher)
