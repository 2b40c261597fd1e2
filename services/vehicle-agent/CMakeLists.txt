# vehicle-agent: spool, delivery state machine and source loading (library, tested) and
# the service main. The spool's schema is schema/NNNN_*.sql (libs/sqlite migrations).
add_library(roadfleet_vehicle_agent_core STATIC src/pass_spool.cpp src/agent_core.cpp src/vehicle_settings.cpp)
target_include_directories(roadfleet_vehicle_agent_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(roadfleet_vehicle_agent_core PUBLIC roadfleet::service_common roadfleet::passfile
                      roadfleet::scenario roadfleet::sqlite spdlog::spdlog)
target_compile_options(roadfleet_vehicle_agent_core PRIVATE -Wall -Wextra)
roadfleet_sql_migrations(roadfleet_vehicle_agent_core DIR ${CMAKE_CURRENT_SOURCE_DIR}/schema
                         NAMESPACE roadfleet::services FUNCTION spool_migrations
                         HEADER roadfleet/vehicle_agent/pass_spool.h)

add_executable(vehicle-agent src/main.cpp)
target_link_libraries(vehicle-agent PRIVATE roadfleet_vehicle_agent_core CLI11::CLI11)
target_compile_options(vehicle-agent PRIVATE -Wall -Wextra)
