# mrac-commission live (docs/commissioning.md): deploy/launch/commission.yaml on loopback, with the real
# gateway, drives (simulated), supervisor and planner; a clean run, a bound abort, a stop.
mrac_add_test(commission_live_test SOURCES commission_live_test.cpp
  DEPS mrac_test_support mrac_config_control LABELS integration commission TIMEOUT 150 RUN_SERIAL)
