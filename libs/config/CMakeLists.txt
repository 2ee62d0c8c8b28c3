# Checked YAML reading: every error names the file, the key path, the bad value and the allowed range.
mrac_add_library(config SOURCES src/config_node.cpp src/config_source.cpp DEPS mrac_common yaml-cpp)

# Domain loaders, one file and one target each, so that pure libraries never see YAML.
#   arm_config.cpp      deploy/robots/arm4.yaml `arm:`            -> mrac::sim::ArmModel
#   drive_config.cpp    deploy/robots/arm4.yaml `drives:`, `bus:` -> mrac::drive config
#   control_config.cpp  deploy/control/*.yaml                     -> mrac::control params
#   warm_start_config.cpp  a joint controller's --save-state file  <-> control::AdaptedState
foreach(domain_lib arm:sim drive:drive control:control warm_start:control)
  string(REPLACE ":" ";" pair ${domain_lib})
  list(GET pair 0 domain)
  list(GET pair 1 lib)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${domain}_config.cpp AND TARGET mrac_${lib})
    add_library(mrac_config_${domain} STATIC src/${domain}_config.cpp)
    target_include_directories(mrac_config_${domain} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(mrac_config_${domain} PUBLIC mrac_config mrac_${lib} PRIVATE mrac_warnings)
  endif()
endforeach()
target_link_libraries(mrac_config_warm_start PRIVATE fmt::fmt)
