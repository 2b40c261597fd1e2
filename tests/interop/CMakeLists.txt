# Cyclone DDS <-> Fast DDS interop test (late-joining Cyclone reader of fleet/section_profiles).
if(NOT ROADFLEET_BUILD_DDS)
  return()
endif()
find_package(CycloneDDS QUIET)
if(NOT CycloneDDS_FOUND)
  message(STATUS "Cyclone DDS not found: interop test skipped")
  return()
endif()

# C types from the same IDL, final extensibility (XCDR1) like fastddsgen's.
idlc_generate(TARGET roadfleet_cyclone_types FILES ${PROJECT_SOURCE_DIR}/idl/roadfleet.idl
              DEFAULT_EXTENSIBILITY final)

add_executable(interop_cyclone_subscriber cyclone_subscriber.c)
target_link_libraries(interop_cyclone_subscriber PRIVATE roadfleet_cyclone_types CycloneDDS::ddsc m)

add_executable(interop_fastdds_publisher fastdds_publisher.cpp)
target_link_libraries(interop_fastdds_publisher PRIVATE roadfleet::transport)

add_test(NAME interop.fastdds_to_cyclone_late_joiner
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_interop.sh
                 $<TARGET_FILE:interop_fastdds_publisher> $<TARGET_FILE:interop_cyclone_subscriber>
                 ${CMAKE_CURRENT_SOURCE_DIR}/cyclonedds_loopback.xml 60)
set_tests_properties(interop.fastdds_to_cyclone_late_joiner PROPERTIES LABELS "interop;transport" TIMEOUT 90)
