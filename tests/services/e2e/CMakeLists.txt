# End-to-end: real store, solver and agent processes on a unique loopback domain, plus a
# Cyclone DDS late joiner reading the store's fleet/section_profiles (every part required).
add_executable(e2e_cyclone_profile_dump cyclone_profile_dump.c)
target_link_libraries(e2e_cyclone_profile_dump PRIVATE roadfleet_cyclone_types CycloneDDS::ddsc)
add_test(NAME services.e2e_store_solver_agents
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_e2e.sh
                 --fleetctl $<TARGET_FILE:fleetctl> --solver $<TARGET_FILE:fleet-solver>
                 --agent $<TARGET_FILE:vehicle-agent> --store $<TARGET_FILE:profile-store>
                 --cyclone $<TARGET_FILE:e2e_cyclone_profile_dump>
                 --source-dir ${PROJECT_SOURCE_DIR})
set_tests_properties(services.e2e_store_solver_agents PROPERTIES LABELS "services;e2e" TIMEOUT 120)
# Trends: the small campaign twice, the second on a deteriorated road (tools/campaign_twice.sh).
add_test(NAME services.e2e_campaign_twice COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_twice.sh)
set_tests_properties(services.e2e_campaign_twice PROPERTIES LABELS "services;e2e" TIMEOUT 300
                     ENVIRONMENT "ROADFLEET_BUILD_DIR=${PROJECT_BINARY_DIR}")
