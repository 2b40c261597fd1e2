roadfleet_library(geo DEPS roadfleet::signal roadfleet::passfile nlohmann_json::nlohmann_json ${GeographicLib_LIBRARIES})
target_include_directories(roadfleet_geo PUBLIC ${GeographicLib_INCLUDE_DIRS})
roadfleet_tests(geo)
