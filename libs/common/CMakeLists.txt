# Header-only core vocabulary: errors and units. Pure libs (control, sim, drive) use only this.
mrac_add_library(common)
# Logging set-up (spdlog). Services only; never in a hot path.
add_library(mrac_logging STATIC src/logging.cpp)
target_include_directories(mrac_logging PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mrac_logging PUBLIC mrac_common spdlog::spdlog PRIVATE mrac_warnings)
