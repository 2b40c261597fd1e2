roadfleet_library(scenario DEPS roadfleet::yaml_file roadfleet::simulation roadfleet::road roadfleet::geo roadfleet::passfile roadfleet::vehicle yaml-cpp ${GeographicLib_LIBRARIES})
roadfleet_tests(scenario DEPS roadfleet::inverse roadfleet::roughness)
