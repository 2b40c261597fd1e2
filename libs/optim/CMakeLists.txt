find_package(Threads REQUIRED)
roadfleet_library(optim DEPS Eigen3::Eigen Threads::Threads)
roadfleet_tests(optim)
roadfleet_benchmark(optim)
