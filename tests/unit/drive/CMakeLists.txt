# Both sides of the bus (libs/drive, the master and the codecs; libs/drive_sim, the simulated
# drive): most of these drive one side against the other.
set(drive_tests cia301 sdo pdo bus_load cia402 simulated_drive simulated_drive_safety
                drive_proxy drive_fuzz)
foreach(name IN LISTS drive_tests)
  mrac_add_test(${name}_test SOURCES ${name}_test.cpp DEPS mrac_drive mrac_drive_sim)
endforeach()
mrac_add_test(drive_alloc_test SOURCES drive_alloc_test.cpp
  DEPS mrac_drive mrac_drive_sim mrac_test_alloc_counter)
mrac_add_benchmark(drive_bench SOURCES drive_bench.cpp DEPS mrac_drive mrac_drive_sim)
