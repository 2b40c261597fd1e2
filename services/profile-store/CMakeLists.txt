# profile-store service: SQLite persistence (libs/store) + DDS republication and queries.
# The ingest queue and the query answering are a small library so that tests can use
# them without a process.
add_library(roadfleet_profile_store_service STATIC src/query_handler.cpp src/store_core.cpp)
add_library(roadfleet::profile_store_service ALIAS roadfleet_profile_store_service)
target_include_directories(roadfleet_profile_store_service PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(roadfleet_profile_store_service PUBLIC roadfleet::service_common roadfleet::store roadfleet::geo
                      spdlog::spdlog)
target_compile_options(roadfleet_profile_store_service PRIVATE -Wall -Wextra)

add_executable(profile-store src/main.cpp)
target_link_libraries(profile-store PRIVATE roadfleet::profile_store_service CLI11::CLI11)
target_compile_options(profile-store PRIVATE -Wall -Wextra)

# Ingest and query figures of the real process (bench/, not run by CTest; README "Studies and benchmarks").
if(ROADFLEET_BUILD_BENCHMARKS)
  add_executable(profile_store_bench bench/ingest_query_bench.cpp)
  target_link_libraries(profile_store_bench PRIVATE roadfleet::transport roadfleet::geo CLI11::CLI11
                        nlohmann_json::nlohmann_json)
  target_compile_definitions(profile_store_bench PRIVATE
    ROADFLEET_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PROFILE_STORE_EXE="$<TARGET_FILE:profile-store>"
    FLEETCTL_EXE="$<TARGET_FILE:fleetctl>")
  add_dependencies(profile_store_bench profile-store fleetctl)
  target_compile_options(profile_store_bench PRIVATE -Wall -Wextra)
endif()
