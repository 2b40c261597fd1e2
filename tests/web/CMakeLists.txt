# Browser test of fleet-web: headless Chromium against services running a campaign
# (skipped, exit 77, when Chromium cannot start). Screenshots in artefacts/ of this dir.
add_test(NAME web.fleet_web_browser
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_web_test.py
                 --fleetctl $<TARGET_FILE:fleetctl> --store $<TARGET_FILE:profile-store>
                 --solver $<TARGET_FILE:fleet-solver> --agent $<TARGET_FILE:vehicle-agent>
                 --web $<TARGET_FILE:fleet-web> --source-dir ${PROJECT_SOURCE_DIR}
                 --artefacts ${CMAKE_CURRENT_BINARY_DIR}/artefacts)
set_tests_properties(web.fleet_web_browser PROPERTIES LABELS "web;services" TIMEOUT 300 SKIP_RETURN_CODE 77)
add_test(NAME web.fleet_web_config
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fleet_web_config_test.py $<TARGET_FILE:fleet-web> ${PROJECT_SOURCE_DIR})
set_tests_properties(web.fleet_web_config PROPERTIES LABELS "web;services" TIMEOUT 120)
