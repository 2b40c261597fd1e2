# fleetctl: the operators' CLI. Offline commands always; DDS commands when the
# transport is built.
set(FLEETCTL_SOURCES src/main.cpp src/invert_command.cpp src/simulate_command.cpp)
foreach(extra solve_command.cpp)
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
