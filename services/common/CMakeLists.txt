mrac_add_library(service
  SOURCES src/paths.cpp src/options.cpp src/signals.cpp src/rt_cli.cpp src/cli_checks.cpp
    src/guarded_main.cpp src/tool_log.cpp src/run_main.cpp src/stop_wait.cpp
  DEPS mrac_common mrac_logging mrac_rt mrac_version CLI11::CLI11)
target_compile_definitions(mrac_service PRIVATE MRAC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_library(mrac_service_dds STATIC src/dds_setup.cpp)
target_link_libraries(mrac_service_dds PUBLIC mrac_service mrac_dds PRIVATE mrac_warnings)
