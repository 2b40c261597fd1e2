# End-to-end: real store, solver and agent processes on a unique loopback domain, plus a
# Cyclone DDS late joiner reading the store's fleet/section_profiles.
if(NOT TARGET fleet-solver OR NOT TARGET vehicle-agent OR NOT TARGET fleetctl)
  return()
endif()
set(_cyclone "")
find_package(CycloneDDS QUIET)
if(TARGET roadfleet_cyclone_types AND TARGET CycloneDDS::ddsc)
  add_executable(e2e_cyclone_profile_dump cyclone_profile_dump.c)
  target_link_libraries(e2e_cyclone_profile_dump PRIVATE roadfleet_cyclone_types CycloneDDS::ddsc)
  set(_cyclone $<TARGET_FILE:e2e_cyclone_profile_dump>)
endif()
set(_store "")
if(TARGET profile-store)
  set(_store $<TARGET_FILE:profile-store>)
endif()
add_test(NAME services.e2e_store_solver_agents
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_e2e.sh
                 --fleetctl $<TARGET_FILE:fleetctl> --solver $<TARGET_FILE:fleet-solver>
                 --agent $<TARGET_FILE:vehicle-agent> --store "${_store}" --cyclone "${_cyclone}"
                 --source-dir ${PROJECT_SOURCE_DIR})
set_tests_properties(services.e2e_store_solver_agents PROPERTIES LABELS "services;e2e" TIMEOUT 120)
