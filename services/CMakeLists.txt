# One folder per process; common/ is the scaffolding they share (CLI, paths, signals, DDS set-up).
file(GLOB MRAC_SERVICE_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(REMOVE_ITEM MRAC_SERVICE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/common)
add_subdirectory(common)
foreach(dir IN LISTS MRAC_SERVICE_DIRS)
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
