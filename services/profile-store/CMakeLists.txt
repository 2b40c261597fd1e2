# profile-store service: SQLite persistence (libs/store) + DDS republication and queries.
# The query answering is a small library so that tests can use it without a process.
add_library(roadfleet_profile_store_service STATIC src/query_handler.cpp)
add_library(roadfleet::profile_store_service ALIAS roadfleet_profile_store_service)
target_include_directories(roadfleet_profile_store_service PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(roadfleet_profile_store_service PUBLIC roadfleet::service_common roadfleet::store roadfleet::geo)
target_compile_options(roadfleet_profile_store_service PRIVATE -Wall -Wextra)

add_executable(profile-store src/main.cpp)
target_link_libraries(profile-store PRIVATE roadfleet::profile_store_service CLI11::CLI11)
target_compile_options(profile-store PRIVATE -Wall -Wextra)
