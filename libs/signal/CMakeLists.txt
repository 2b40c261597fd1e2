roadfleet_library(signal DEPS Eigen3::Eigen)
roadfleet_tests(signal)
