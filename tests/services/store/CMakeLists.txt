# profile-store tests (label "services"): ingest queue, query answering and IDL <-> record conversions
# in-process; the real profile-store and fleetctl processes on a private DDS domain.
add_executable(profile_store_service_tests query_handler_test.cpp store_records_test.cpp store_core_test.cpp)
target_link_libraries(profile_store_service_tests PRIVATE roadfleet::profile_store_service GTest::gtest_main)
gtest_discover_tests(profile_store_service_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS services TIMEOUT 60)

add_executable(profile_store_process_tests profile_store_process_test.cpp)
target_link_libraries(profile_store_process_tests PRIVATE roadfleet::profile_store_service nlohmann_json::nlohmann_json
                      GTest::gtest_main)
target_compile_definitions(profile_store_process_tests PRIVATE
  ROADFLEET_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PROFILE_STORE_EXE="$<TARGET_FILE:profile-store>"
  FLEETCTL_EXE="$<TARGET_FILE:fleetctl>")
add_dependencies(profile_store_process_tests profile-store fleetctl)
gtest_discover_tests(profile_store_process_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS services TIMEOUT 120)
