# DDS transport: configuration, participant, typed endpoints, shutdown signal.
# No numeric libraries here: services wire libs/* to this.
roadfleet_library(transport DEPS roadfleet::idl fastrtps fastcdr yaml-cpp spdlog::spdlog)
target_compile_definitions(roadfleet_transport PRIVATE ROADFLEET_TRANSPORT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Tests: own executable (not roadfleet_tests) to label them "transport"
# (run alone with `ctest -L transport`). Each test process uses its own DDS domain.
file(GLOB _transport_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*.cpp)
add_executable(transport_tests ${_transport_test_sources})
target_link_libraries(transport_tests PRIVATE roadfleet::transport GTest::gtest_main)
target_compile_definitions(transport_tests PRIVATE ROADFLEET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(transport_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS transport TIMEOUT 60)

# Throughput tool (plain executable: prints samples/s and MB/s per participant profile).
add_executable(transport_bench ${CMAKE_CURRENT_SOURCE_DIR}/bench/throughput.cpp)
target_link_libraries(transport_bench PRIVATE roadfleet::transport)
target_compile_definitions(transport_bench PRIVATE ROADFLEET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
