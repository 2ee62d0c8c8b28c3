# unit/<lib>/ tests one library each; integration/ runs real processes on loopback.
add_subdirectory(support)
file(GLOB MRAC_UNIT_TEST_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/unit/*)
foreach(dir IN LISTS MRAC_UNIT_TEST_DIRS)
  add_subdirectory(${dir})
endforeach()
add_subdirectory(integration)
add_subdirectory(fuzz)
