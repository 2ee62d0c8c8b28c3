# mrac_generate_idl(<target> IDLS <file.idl>...)
# Runs fastddsgen at build time into the build tree and wraps the result in a
# static library. Plain IDL only: no -typeobject, so other DDS implementations
# (Cyclone DDS) match our topics. Headers are SYSTEM includes, so
# warnings-as-errors applies to our code only.
function(mrac_generate_idl target)
  cmake_parse_arguments(ARG "" "" "IDLS" ${ARGN})
  set(out_dir ${CMAKE_CURRENT_BINARY_DIR}/generated/mrac_msgs)
  file(MAKE_DIRECTORY ${out_dir})
  set(sources "")
  foreach(idl IN LISTS ARG_IDLS)
    get_filename_component(abs ${idl} ABSOLUTE)
    get_filename_component(stem ${idl} NAME_WE)
    set(outs ${out_dir}/${stem}.h ${out_dir}/${stem}.cxx
             ${out_dir}/${stem}PubSubTypes.h ${out_dir}/${stem}PubSubTypes.cxx)
    add_custom_command(
      OUTPUT ${outs}
      COMMAND ${MRAC_FASTDDSGEN} -replace -d ${out_dir} -I ${CMAKE_CURRENT_SOURCE_DIR} ${abs}
      DEPENDS ${abs}
      COMMENT "fastddsgen ${stem}.idl"
      VERBATIM)
    list(APPEND sources ${out_dir}/${stem}.cxx ${out_dir}/${stem}PubSubTypes.cxx)
  endforeach()
  add_library(${target} STATIC ${sources})
  target_include_directories(${target} SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
  target_link_libraries(${target} PUBLIC fastcdr fastrtps)
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  # Generated code is not ours to warn about.
  target_compile_options(${target} PRIVATE -w)
endfunction()
