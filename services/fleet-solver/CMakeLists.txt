# fleet-solver: core (no DDS in its logic; DDS types for messages), its state file and the
# service main. The state file's schema is schema/NNNN_*.sql (libs/sqlite migrations).
add_library(roadfleet_fleet_solver_core STATIC src/ack_gate.cpp src/pass_body.cpp src/pass_validation.cpp src/section_passes.cpp src/section_share.cpp
            src/solver_core.cpp src/state_db.cpp src/worker_pool.cpp)
target_include_directories(roadfleet_fleet_solver_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(roadfleet_fleet_solver_core PUBLIC roadfleet::service_common roadfleet::pipeline
                      roadfleet::geo roadfleet::passfile roadfleet::sqlite spdlog::spdlog)
target_compile_options(roadfleet_fleet_solver_core PRIVATE -Wall -Wextra)
roadfleet_sql_migrations(roadfleet_fleet_solver_core DIR ${CMAKE_CURRENT_SOURCE_DIR}/schema
                         NAMESPACE roadfleet::services FUNCTION solver_state_migrations
                         HEADER roadfleet/fleet_solver/state_db.h)

add_executable(fleet-solver src/main.cpp)
target_link_libraries(fleet-solver PRIVATE roadfleet_fleet_solver_core)
target_compile_options(fleet-solver PRIVATE -Wall -Wextra)

# Ingest benchmark of a running fleet-solver (tools/bench/service_path.sh).
add_executable(fleet_solver_ingest_bench bench/ingest_bench.cpp)
target_link_libraries(fleet_solver_ingest_bench PRIVATE roadfleet_fleet_solver_core roadfleet::transport CLI11::CLI11)
target_compile_options(fleet_solver_ingest_bench PRIVATE -Wall -Wextra)
