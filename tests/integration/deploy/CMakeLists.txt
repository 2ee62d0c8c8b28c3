# Deployment artefacts (docs/deployment.md): the systemd units verify; skip (77) without systemd-analyze.
add_test(NAME deploy.systemd_units_verify
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/systemd_verify.sh ${PROJECT_SOURCE_DIR}
          ${CMAKE_BINARY_DIR}/test-out/systemd_verify)
set_tests_properties(deploy.systemd_units_verify PROPERTIES
  LABELS "integration;deploy" TIMEOUT 60 SKIP_RETURN_CODE 77)
add_test(NAME deploy.install_into_destdir_and_run
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR}
          ${CMAKE_BINARY_DIR}/test-out/install_test)
set_tests_properties(deploy.install_into_destdir_and_run PROPERTIES
  LABELS "integration;deploy" TIMEOUT 90)
add_test(NAME deploy.debian_package_unpacks_and_runs
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR}
          ${CMAKE_BINARY_DIR}/test-out/deb_test deb)
set_tests_properties(deploy.debian_package_unpacks_and_runs PROPERTIES
  LABELS "integration;deploy" TIMEOUT 90 SKIP_RETURN_CODE 77)
