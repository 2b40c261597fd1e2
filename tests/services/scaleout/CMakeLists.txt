# Scale-out on DDS (issue 10, docs/decisions.md D26; labels "services" and "scaleout"):
# three fleet-solvers and two profile-stores on loopback share the work; one of each is
# SIGKILLed mid-campaign; the result is checked against the offline `fleetctl solve`.
add_test(NAME services.scaleout
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_scaleout.sh --fleetctl $<TARGET_FILE:fleetctl>
                 --solver $<TARGET_FILE:fleet-solver> --agent $<TARGET_FILE:vehicle-agent>
                 --store $<TARGET_FILE:profile-store> --source-dir ${PROJECT_SOURCE_DIR})
set_tests_properties(services.scaleout PROPERTIES LABELS "services;scaleout" TIMEOUT 400 SKIP_RETURN_CODE 77)
