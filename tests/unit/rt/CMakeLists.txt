mrac_add_test(rt_test SOURCES latency_stats_test.cpp periodic_clock_test.cpp DEPS mrac_rt)
