# Conversions between the libraries' value types and the IDL types, the query protocol,
# and the pieces every service main shares (start-up/shutdown skeleton, config, logging,
# health). Each file is one concept.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(roadfleet_service_common STATIC ${sources})
add_library(roadfleet::service_common ALIAS roadfleet_service_common)
target_include_directories(roadfleet_service_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(roadfleet_service_common PUBLIC roadfleet::transport roadfleet::pipeline roadfleet::passfile roadfleet::store
                      roadfleet::vehicle roadfleet::yaml_file yaml-cpp spdlog::spdlog CLI11::CLI11)
file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*.cpp)
add_executable(service_common_tests ${test_sources})
target_link_libraries(service_common_tests PRIVATE roadfleet::service_common GTest::gtest_main)
gtest_discover_tests(service_common_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
