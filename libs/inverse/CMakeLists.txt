roadfleet_library(inverse DEPS roadfleet::vehicle roadfleet::signal)
roadfleet_tests(inverse DEPS roadfleet::simulation roadfleet::roughness)
roadfleet_benchmark(inverse DEPS roadfleet::simulation)
