roadfleet_library(vehicle DEPS Eigen3::Eigen yaml-cpp)
roadfleet_tests(vehicle)
