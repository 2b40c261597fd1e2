roadfleet_library(signal DEPS Eigen3::Eigen PkgConfig::FFTW3)
roadfleet_tests(signal)
