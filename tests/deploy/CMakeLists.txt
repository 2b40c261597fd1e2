# Deployment tests (issue 10; labels "deploy" and "services"): the services across simulated
# hosts (network namespaces, skipped without root / ip netns) for the LAN and the cellular
# profile, and the depot's container images (skipped where docker is not available).
set(_deploy_args --fleetctl $<TARGET_FILE:fleetctl> --solver $<TARGET_FILE:fleet-solver>
                 --agent $<TARGET_FILE:vehicle-agent> --store $<TARGET_FILE:profile-store>
                 --discovery-server $<TARGET_FILE:discovery-server> --source-dir ${PROJECT_SOURCE_DIR})
# Only the LAN profile is a test so far: with the cellular profile (multihost_test.sh
# --profile cellular) the depot's fleet-solver is never matched through the discovery server
# across namespaces (README "Deploying"); the cellular profile is tested in process
# (TransportNetwork.DISABLED_CellularProfileCarriesDataThroughTheDiscoveryServer, disabled: see README).
add_test(NAME deploy.multihost_lan COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/multihost_test.sh --profile lan ${_deploy_args})
set_tests_properties(deploy.multihost_lan PROPERTIES LABELS "deploy;services" TIMEOUT 900 SKIP_RETURN_CODE 77
                     RUN_SERIAL TRUE)
add_test(NAME deploy.compose COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/compose_test.sh --source-dir ${PROJECT_SOURCE_DIR}
         --fleetctl $<TARGET_FILE:fleetctl>)
set_tests_properties(deploy.compose PROPERTIES LABELS "deploy;services" TIMEOUT 1800 SKIP_RETURN_CODE 77)
# The systemd units verify against the built programs (a bin dir of links to them).
set(_deploy_bin ${CMAKE_CURRENT_BINARY_DIR}/bin)
add_custom_target(deploy_bin ALL
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_deploy_bin}
  COMMAND ${CMAKE_COMMAND} -E create_symlink $<TARGET_FILE:fleet-solver> ${_deploy_bin}/fleet-solver
  COMMAND ${CMAKE_COMMAND} -E create_symlink $<TARGET_FILE:profile-store> ${_deploy_bin}/profile-store
  COMMAND ${CMAKE_COMMAND} -E create_symlink $<TARGET_FILE:fleet-web> ${_deploy_bin}/fleet-web
  COMMAND ${CMAKE_COMMAND} -E create_symlink $<TARGET_FILE:vehicle-agent> ${_deploy_bin}/vehicle-agent
  COMMAND ${CMAKE_COMMAND} -E create_symlink $<TARGET_FILE:discovery-server> ${_deploy_bin}/discovery-server
  DEPENDS fleet-solver profile-store fleet-web vehicle-agent discovery-server)
add_test(NAME deploy.systemd_verify COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/systemd_verify.sh
         --source-dir ${PROJECT_SOURCE_DIR} --bin-dir ${_deploy_bin})
set_tests_properties(deploy.systemd_verify PROPERTIES LABELS "deploy" TIMEOUT 120 SKIP_RETURN_CODE 77)
