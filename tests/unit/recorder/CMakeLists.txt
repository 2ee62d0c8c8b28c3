# Unit tests of mrac-record's pure parts: the gap count, reopening a CSV after a restart, the
# summary file.
mrac_add_test(gap_counter_test SOURCES gap_counter_test.cpp DEPS mrac_recorder_core)
mrac_add_test(csv_file_test SOURCES csv_file_test.cpp DEPS mrac_recorder_core)
mrac_add_test(summary_test SOURCES summary_test.cpp DEPS mrac_recorder_core)
