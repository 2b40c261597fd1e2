# fleet-solver: core (no DDS in its logic; DDS types for messages) + the service main.
add_library(roadfleet_fleet_solver_core STATIC src/pass_validation.cpp src/solver_core.cpp)
target_include_directories(roadfleet_fleet_solver_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(roadfleet_fleet_solver_core PUBLIC roadfleet::service_common roadfleet::pipeline
                      roadfleet::geo roadfleet::passfile SQLite::SQLite3 spdlog::spdlog)
target_compile_options(roadfleet_fleet_solver_core PRIVATE -Wall -Wextra)

add_executable(fleet-solver src/main.cpp)
target_link_libraries(fleet-solver PRIVATE roadfleet_fleet_solver_core CLI11::CLI11)
