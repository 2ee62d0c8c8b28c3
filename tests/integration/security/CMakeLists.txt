# DDS Security (docs/security.md): a secured system against rogue participants, and
# mrac-launch --secure. Every test makes its PKI with deploy/security/make-pki.
mrac_add_executable(security_rogue SOURCES security_rogue.cpp DEPS mrac_service_dds)
mrac_add_test(security_rogue_test SOURCES security_rogue_test.cpp
  DEPS mrac_fault_test_support mrac_common LABELS fault security TIMEOUT 300 RUN_SERIAL)
add_dependencies(security_rogue_test security_rogue mrac_ros2_bridge)
mrac_add_test(security_launch_test SOURCES security_launch_test.cpp
  DEPS mrac_test_support LABELS integration security TIMEOUT 120)
