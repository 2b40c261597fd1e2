# Hostile DDS input: the real profile-store and fleet-solver on a private loopback domain,
# a hostile participant (hostile_input) publishing malformed samples on every topic they
# read; each is rejected with a reason, both stay up, VmRSS stays within a bound.
add_executable(hostile_input hostile_input.cpp)
target_link_libraries(hostile_input PRIVATE roadfleet::service_common roadfleet::geo CLI11::CLI11)
add_test(NAME services.hostile_input
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_hostile.sh
                 --fleetctl $<TARGET_FILE:fleetctl> --solver $<TARGET_FILE:fleet-solver>
                 --store $<TARGET_FILE:profile-store> --hostile $<TARGET_FILE:hostile_input>
                 --source-dir ${PROJECT_SOURCE_DIR})
set_tests_properties(services.hostile_input PROPERTIES LABELS "services;hostile" TIMEOUT 300)
