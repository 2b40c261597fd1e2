roadfleet_library(road DEPS roadfleet::signal)
roadfleet_tests(road)
