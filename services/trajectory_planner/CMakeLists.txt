# mrac-planner: publishes each gateway cycle's JointSetpoint from the pure planning core.
mrac_add_executable(mrac_planner OUTPUT mrac-planner
  SOURCES main.cpp planner_node.cpp
  DEPS mrac_service_dds mrac_planning mrac_safety mrac_config_arm)
