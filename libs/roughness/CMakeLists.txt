roadfleet_library(roughness DEPS roadfleet::signal roadfleet::road)
roadfleet_tests(roughness)
roadfleet_benchmark(roughness)
