# mrac-bench-loop: the loop benchmark (docs/performance.md). The measuring is done by bench_loop.py
# (standard-library Python); this wrapper runs it with the bin folder it sits in.
mrac_add_executable(mrac_bench_loop OUTPUT mrac-bench-loop SOURCES main.cpp DEPS mrac_service)
target_compile_definitions(mrac_bench_loop PRIVATE
  MRAC_BENCH_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/bench_loop.py"
  MRAC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# mrac-watch-probe: a watcher's wake-ups with a listener or polled reads (docs/performance.md).
mrac_add_executable(mrac_watch_probe OUTPUT mrac-watch-probe SOURCES watch_probe.cpp
  DEPS mrac_service_dds)
