# A Cyclone DDS peer of the running system (docs/topics.md), ctest label `interop`. Its types come
# from the same idl/ files as ours, by Cyclone's idlc at build time: no type is written twice.
# -t: no type information in the descriptors, as fastddsgen runs without -typeobject.
find_package(CycloneDDS CONFIG QUIET)
find_program(MRAC_IDLC idlc)
if(NOT CycloneDDS_FOUND OR NOT MRAC_IDLC)
  message(FATAL_ERROR
    "Cyclone DDS is missing (CycloneDDS cmake config: '${CycloneDDS_DIR}', idlc: '${MRAC_IDLC}'). "
    "The interop tests need it: apt-get install cyclonedds-dev cyclonedds-tools "
    "(deploy/lib/setup.sh installs it with the other packages).")
endif()
enable_language(C)

file(GLOB mrac_cyclone_idls CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/idl/*.idl
  ${PROJECT_SOURCE_DIR}/idl/ros2/*.idl)
set(out_dir ${CMAKE_CURRENT_BINARY_DIR}/cyclone_types)
file(MAKE_DIRECTORY ${out_dir})
set(cyclone_sources "")
foreach(idl IN LISTS mrac_cyclone_idls)
  get_filename_component(stem ${idl} NAME_WE)
  add_custom_command(
    OUTPUT ${out_dir}/${stem}.c ${out_dir}/${stem}.h
    COMMAND ${MRAC_IDLC} -t -o ${out_dir} ${idl}
    DEPENDS ${idl}
    COMMENT "idlc ${stem}.idl"
    VERBATIM)
  list(APPEND cyclone_sources ${out_dir}/${stem}.c)
endforeach()
add_library(mrac_cyclone_types STATIC ${cyclone_sources})
target_include_directories(mrac_cyclone_types SYSTEM PUBLIC ${out_dir})
target_link_libraries(mrac_cyclone_types PUBLIC CycloneDDS::ddsc)
target_compile_options(mrac_cyclone_types PRIVATE -w)  # generated code

mrac_add_executable(cyclone_peer OUTPUT mrac-cyclone-peer SOURCES cyclone_peer.cpp
  DEPS mrac_cyclone_types)
mrac_add_test(interop_test SOURCES interop_test.cpp DEPS mrac_system_test_support
  LABELS integration interop TIMEOUT 200 RUN_SERIAL)
add_dependencies(interop_test cyclone_peer mrac_supervisor mrac_ros2_bridge)
mrac_add_test(wireshark_test SOURCES wireshark_test.cpp DEPS mrac_system_test_support
  LABELS integration interop TIMEOUT 150 RUN_SERIAL)
mrac_add_test(statistics_test SOURCES statistics_test.cpp DEPS mrac_test_support mrac_service_dds
  LABELS integration interop TIMEOUT 60)
add_dependencies(statistics_test mrac_supervisor)
mrac_add_test(ros2_bridge_test SOURCES ros2_bridge_test.cpp DEPS mrac_ros2_bridge_core
  LABELS unit interop)
