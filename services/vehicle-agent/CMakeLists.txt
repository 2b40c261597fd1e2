# vehicle-agent: spool + source loading (library, tested) and the service main.
add_library(roadfleet_vehicle_agent_core STATIC src/pass_spool.cpp src/vehicle_settings.cpp)
target_include_directories(roadfleet_vehicle_agent_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           ${PROJECT_SOURCE_DIR}/services/fleet-solver/include)
target_link_libraries(roadfleet_vehicle_agent_core PUBLIC roadfleet::service_common roadfleet::passfile
                      roadfleet::scenario SQLite::SQLite3 spdlog::spdlog)
target_compile_options(roadfleet_vehicle_agent_core PRIVATE -Wall -Wextra)

add_executable(vehicle-agent src/main.cpp)
target_link_libraries(vehicle-agent PRIVATE roadfleet_vehicle_agent_core CLI11::CLI11)
