roadfleet_library(campaign DEPS roadfleet::yaml_file roadfleet::road roadfleet::simulation roadfleet::vehicle roadfleet::passfile roadfleet::geo
                  yaml-cpp ${GeographicLib_LIBRARIES})
roadfleet_tests(campaign)
