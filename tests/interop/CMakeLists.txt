# Cyclone DDS <-> Fast DDS interop test (late-joining Cyclone reader of fleet/section_profiles).
# CycloneDDS is found (REQUIRED) by the top-level CMakeLists.txt whenever DDS is built.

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
