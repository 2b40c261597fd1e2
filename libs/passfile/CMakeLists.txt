roadfleet_library(passfile DEPS roadfleet::vehicle)
roadfleet_tests(passfile)
