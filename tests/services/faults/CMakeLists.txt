# Fault tests (issue 9; labels "services" and "faults"): real store, solver and agent
# processes on a private DDS domain each, killed, starved of their solver, given broken or
# full disks. lib.sh holds the shared helpers, check_state.py the checks on the databases (run_checks.py: what it shares with scaleout/check_scaleout.py).
set(_faults_args --fleetctl $<TARGET_FILE:fleetctl> --solver $<TARGET_FILE:fleet-solver>
                 --agent $<TARGET_FILE:vehicle-agent> --store $<TARGET_FILE:profile-store>
                 --source-dir ${PROJECT_SOURCE_DIR})
foreach(_t crash lost_solver_db depot_outage corrupt_db disk_trouble)
  add_test(NAME services.faults_${_t} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/${_t}_test.sh ${_faults_args})
  set_tests_properties(services.faults_${_t} PROPERTIES LABELS "services;faults" TIMEOUT 900 SKIP_RETURN_CODE 77)
endforeach()
