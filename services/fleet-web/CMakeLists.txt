# fleet-web: read-only web page (map, section and fleet pages, JSON/GeoJSON/CSV) over the
# DDS state topics. The view, the JSON and the HTTP routes are a small library so that
# tests use them without a process; the pages are files in web/ (fleet_web.static_dir).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)  # Debian libcpp-httplib-dev

add_library(roadfleet_fleet_web_core STATIC src/fleet_view.cpp src/web_json.cpp src/web_server.cpp
            src/store_query_client.cpp src/web_exports.cpp)
target_include_directories(roadfleet_fleet_web_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(roadfleet_fleet_web_core PUBLIC roadfleet::service_common roadfleet::export roadfleet::geo
                      PkgConfig::CPP_HTTPLIB spdlog::spdlog nlohmann_json::nlohmann_json)
target_compile_options(roadfleet_fleet_web_core PRIVATE -Wall -Wextra)

add_executable(fleet-web src/main.cpp)
target_link_libraries(fleet-web PRIVATE roadfleet_fleet_web_core CLI11::CLI11)
target_compile_options(fleet-web PRIVATE -Wall -Wextra)

file(GLOB _fleet_web_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*.cpp)
add_executable(fleet_web_tests ${_fleet_web_tests})
target_link_libraries(fleet_web_tests PRIVATE roadfleet_fleet_web_core GTest::gtest_main)
target_compile_definitions(fleet_web_tests PRIVATE ROADFLEET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(fleet_web_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "unit;web")
