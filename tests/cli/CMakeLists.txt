add_test(NAME cli.fleetctl_end_to_end
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fleetctl_cli_test.sh $<TARGET_FILE:fleetctl>)
set_tests_properties(cli.fleetctl_end_to_end PROPERTIES LABELS cli TIMEOUT 300)
