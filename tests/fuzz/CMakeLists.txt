# Fuzzing the receive path end to end: CAN-ETH datagram -> frames -> CiA 301/402 decoders,
# SimulatedDrive, DriveProxy. cia_fuzz_test (10^5 inputs) is in ctest; cia_fuzz (10^6 by
# default) is built here but run by hand or by tools/fault_report.sh, outside CI's budget.
mrac_add_test(cia_fuzz_test SOURCES cia_fuzz_test.cpp DEPS mrac_can mrac_drive mrac_drive_sim
  LABELS fault fuzz TIMEOUT 300)
add_executable(cia_fuzz cia_fuzz.cpp)
target_link_libraries(cia_fuzz PRIVATE mrac_warnings mrac_can mrac_drive mrac_drive_sim)
set_target_properties(cia_fuzz PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

