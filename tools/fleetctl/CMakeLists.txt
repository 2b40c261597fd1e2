# fleetctl: the operators' CLI. Offline commands always; DDS commands when the
# transport is built.
set(FLEETCTL_SOURCES src/main.cpp src/invert_command.cpp src/simulate_command.cpp)
foreach(extra solve_command.cpp evaluate_command.cpp)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${extra})
    list(APPEND FLEETCTL_SOURCES src/${extra})
    string(REPLACE ".cpp" "" flag ${extra})
    string(TOUPPER ${flag} flag)
    list(APPEND FLEETCTL_DEFINES FLEETCTL_HAS_${flag})
  endif()
endforeach()
add_executable(fleetctl ${FLEETCTL_SOURCES})
target_compile_definitions(fleetctl PRIVATE ${FLEETCTL_DEFINES})
target_link_libraries(fleetctl PRIVATE roadfleet::inverse roadfleet::passfile roadfleet::scenario roadfleet::vehicle
                      CLI11::CLI11 spdlog::spdlog)
if(TARGET roadfleet_pipeline)
  target_link_libraries(fleetctl PRIVATE roadfleet::pipeline)
endif()

# DDS commands (status, sections, show, vehicles, export, resolve) when the transport is built.
if(TARGET roadfleet_service_common AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/dds_commands.cpp)
  target_sources(fleetctl PRIVATE src/dds_commands.cpp)
  target_compile_definitions(fleetctl PRIVATE FLEETCTL_HAS_DDS_COMMANDS)
  target_link_libraries(fleetctl PRIVATE roadfleet::service_common)
endif()
