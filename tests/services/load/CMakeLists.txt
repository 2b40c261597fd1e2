# Load test (label "load", a few minutes): >= 100 simulated vehicles in 4 agent processes
# (load_agents: the vehicle-agent's AgentCore and spool) sending passes at a fixed rate to
# the real fleet-solver and profile-store; zero loss, acks exactly once, rate held, VmRSS
# over time. Heavier runs: tools/bench/load.sh.
add_executable(load_agents load_agents.cpp)
target_link_libraries(load_agents PRIVATE roadfleet_vehicle_agent_core CLI11::CLI11)
add_test(NAME services.load_100_vehicles
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_load.sh
                 --fleetctl $<TARGET_FILE:fleetctl> --solver $<TARGET_FILE:fleet-solver>
                 --store $<TARGET_FILE:profile-store> --agents $<TARGET_FILE:load_agents>
                 --source-dir ${PROJECT_SOURCE_DIR})
# About 5 minutes: the fleet's simulation, 240 s of release and the drain; RSS flat from
# 110 s on (run_load.sh). It was disabled until the fleet-solver kept no pass data in memory (D21).
set_tests_properties(services.load_100_vehicles PROPERTIES LABELS "load" TIMEOUT 480)
# Smoke test of the capacity benchmark (tools/bench/capacity.sh, 1000 vehicles): the same
# driver with 20 vehicles at 2 passes/s for 60 s (label "bench"; about two minutes).
add_test(NAME services.capacity_smoke
         COMMAND ${PROJECT_SOURCE_DIR}/tools/bench/capacity.sh ${PROJECT_BINARY_DIR}
                 --vehicles 20 --processes 2 --rate 2 --duration-s 60)
set_tests_properties(services.capacity_smoke PROPERTIES LABELS "bench;services" TIMEOUT 300)
