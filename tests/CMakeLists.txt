# unit/<lib>/ tests one library each; integration/ runs real processes on loopback.
file(GLOB MRAC_TEST_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/unit/* ${CMAKE_CURRENT_SOURCE_DIR}/integration)
foreach(dir IN LISTS MRAC_TEST_DIRS)
  if(EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
