roadfleet_library(simulation DEPS roadfleet::vehicle roadfleet::signal)
roadfleet_tests(simulation)
