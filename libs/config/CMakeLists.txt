# Checked YAML reading: every error names the file, the key path, the bad value and the allowed range.
# Domain loaders (robot, controller gains, launch) live beside it, one file each.
file(GLOB MRAC_CONFIG_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
mrac_add_library(config
  SOURCES ${MRAC_CONFIG_SOURCES}
  DEPS mrac_common yaml-cpp)
foreach(lib control sim drive)
  if(TARGET mrac_${lib})
    target_link_libraries(mrac_config PUBLIC mrac_${lib})
  endif()
endforeach()
