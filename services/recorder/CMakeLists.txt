# mrac-record: every sample of every topic to <out>/<Topic>.csv, flushed at least once a second.
if(TARGET mrac_service_dds)
  mrac_add_executable(mrac_recorder OUTPUT mrac-record
    SOURCES main.cpp recorder.cpp
    DEPS mrac_service_dds)
endif()
