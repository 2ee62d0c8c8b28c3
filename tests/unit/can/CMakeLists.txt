mrac_add_test(caneth_codec_test SOURCES caneth_codec_test.cpp DEPS mrac_can)
mrac_add_test(bus_uri_test SOURCES bus_uri_test.cpp DEPS mrac_can)
mrac_add_test(caneth_bus_test SOURCES caneth_bus_test.cpp DEPS mrac_can LABELS integration can)
mrac_add_test(socketcan_bus_test SOURCES socketcan_bus_test.cpp DEPS mrac_can LABELS integration can)
mrac_add_test(bus_log_test SOURCES bus_log_test.cpp DEPS mrac_can)
mrac_add_test(faulty_bus_test SOURCES faulty_bus_test.cpp DEPS mrac_can)
# Replaces the global operator new to count allocations: keep it in its own executable.
mrac_add_test(can_no_allocation_test SOURCES no_allocation_test.cpp DEPS mrac_can LABELS integration can)

mrac_add_benchmark(caneth_bench SOURCES caneth_bench.cpp DEPS mrac_can)

# The long seeded fuzz run (10^6 inputs by default), outside ctest: build and run caneth_fuzz.
# caneth_fuzz_target.cpp is the libFuzzer entry point; it is built with clang by hand (see there).
add_executable(caneth_fuzz caneth_fuzz.cpp)
target_link_libraries(caneth_fuzz PRIVATE mrac_warnings mrac_can)
set_target_properties(caneth_fuzz PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
