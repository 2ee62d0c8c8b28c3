mrac_add_executable(mrac_report OUTPUT mrac-report
  SOURCES main.cpp csv_table.cpp run_table.cpp
  DEPS mrac_service mrac_wire)
