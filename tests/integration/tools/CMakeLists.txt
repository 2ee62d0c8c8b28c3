# The operator tools (mrac-launch, mrac-record, mrac-monitor, mrac-move) against stand-in
# processes: no other service is needed. Each test takes its own DDS domain.
mrac_add_executable(tools_standin SOURCES standin.cpp)
mrac_add_executable(tools_topic_pub SOURCES topic_pub.cpp DEPS mrac_service_dds)
set(tool_tests
  launcher:mrac_launcher
  recorder:mrac_recorder
  recorder_restart:mrac_recorder
  monitor:mrac_monitor
  monitor_terminal:mrac_monitor
  move:mrac_move)
foreach(pair IN LISTS tool_tests)
  string(REPLACE ":" ";" pair ${pair})
  list(GET pair 0 name)
  list(GET pair 1 tool)
  mrac_add_test(tools_${name}_test SOURCES ${name}_test.cpp
    DEPS mrac_test_support mrac_service_dds LABELS integration tools TIMEOUT 120)
  add_dependencies(tools_${name}_test ${tool} tools_standin tools_topic_pub)
endforeach()
add_dependencies(tools_move_test mrac_recorder mrac_planner)
# deploy/plotjuggler's layout against the recorder's CSV headers (tools/plotjuggler_csv.py).
mrac_add_test(tools_plotjuggler_layout_test SOURCES plotjuggler_layout_test.cpp
  DEPS mrac_test_support LABELS integration TIMEOUT 120)
add_dependencies(tools_plotjuggler_layout_test mrac_recorder tools_topic_pub)
# mrac-move's MotionResult and the end of a normal run, against the whole system.
mrac_add_test(tools_move_result_test SOURCES move_result_test.cpp
  DEPS mrac_system_test_support mrac_common LABELS integration system TIMEOUT 300 RUN_SERIAL)
