# fleetctl: the operators' CLI. Offline commands always; the DDS commands (status,
# sections, show, vehicles, export, resolve) are part of the DDS build (ROADFLEET_BUILD_DDS).
add_executable(fleetctl src/main.cpp src/invert_command.cpp src/simulate_command.cpp src/solve_command.cpp
               src/evaluate_command.cpp)
target_link_libraries(fleetctl PRIVATE roadfleet::inverse roadfleet::passfile roadfleet::pipeline roadfleet::scenario
                      roadfleet::vehicle CLI11::CLI11 spdlog::spdlog)
if(ROADFLEET_BUILD_DDS)
  target_sources(fleetctl PRIVATE src/dds_commands.cpp)
  target_compile_definitions(fleetctl PRIVATE FLEETCTL_HAS_DDS_COMMANDS)
  target_link_libraries(fleetctl PRIVATE roadfleet::service_common)
endif()
