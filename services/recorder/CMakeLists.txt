# mrac-record: every sample of every topic to <out>/<Topic>.csv, flushed at least once a second;
# the gaps in every writer's sequence numbers in <out>/summary.json.
# mrac_recorder_core: the pure parts (gap count, CSV reopening, summary), unit-tested.
add_library(mrac_recorder_core STATIC gap_counter.cpp csv_file.cpp summary.cpp)
target_include_directories(mrac_recorder_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mrac_recorder_core PUBLIC mrac_common PRIVATE mrac_warnings)
mrac_add_executable(mrac_recorder OUTPUT mrac-record
  SOURCES main.cpp recorder.cpp
  DEPS mrac_service_dds mrac_recorder_core)
