roadfleet_library(vehicle DEPS Eigen3::Eigen roadfleet::yaml_file yaml-cpp)
roadfleet_tests(vehicle)
