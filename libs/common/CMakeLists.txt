# Header-only core vocabulary: errors and units. Pure libs (control, sim, drive) use only this.
mrac_add_library(common)
# Logging set-up (spdlog). Services only; never in a hot path.
add_library(mrac_logging STATIC src/logging.cpp)
target_include_directories(mrac_logging PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mrac_logging PUBLIC mrac_common spdlog::spdlog PRIVATE mrac_warnings)
# The build's version (git describe), regenerated at every build; see version.hpp.
set(MRAC_VERSION_CPP ${CMAKE_BINARY_DIR}/generated/mrac_version.cpp)
add_custom_target(mrac_version_source
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${MRAC_VERSION_CPP}
          -DPROJECT_VERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/MracVersionScript.cmake
  BYPRODUCTS ${MRAC_VERSION_CPP}
  COMMENT "git describe -> mrac_version.cpp" VERBATIM)
add_library(mrac_version STATIC ${MRAC_VERSION_CPP})
add_dependencies(mrac_version mrac_version_source)
target_link_libraries(mrac_version PUBLIC mrac_common PRIVATE mrac_warnings)
