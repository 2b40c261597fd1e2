# DDS Security: secured services, outsiders, role permissions (label "security").
add_executable(security_probe security_probe.cpp)
target_link_libraries(security_probe PRIVATE roadfleet::service_common roadfleet::transport fastrtps)
add_test(NAME security.secured_services_and_roles
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_security.sh
                 --fleetctl $<TARGET_FILE:fleetctl> --solver $<TARGET_FILE:fleet-solver>
                 --agent $<TARGET_FILE:vehicle-agent> --store $<TARGET_FILE:profile-store>
                 --probe $<TARGET_FILE:security_probe> --source-dir ${PROJECT_SOURCE_DIR})
set_tests_properties(security.secured_services_and_roles PROPERTIES LABELS "security;services" TIMEOUT 240)
