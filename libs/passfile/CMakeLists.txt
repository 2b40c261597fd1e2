roadfleet_library(passfile DEPS roadfleet::vehicle Boost::headers)
roadfleet_tests(passfile)
