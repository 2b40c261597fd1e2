roadfleet_library(signal DEPS Eigen3::Eigen)
roadfleet_tests(signal)
# The FFT butterflies (Eigen's kissfft, instantiated in fft_plans.cpp) vectorised: the same
# values, as -O3 neither reassociates nor fuses multiply-adds on the base x86-64 target.
set_source_files_properties(src/fft_plans.cpp PROPERTIES COMPILE_OPTIONS -O3)
