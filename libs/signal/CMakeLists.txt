roadfleet_library(signal DEPS Eigen3::Eigen)
roadfleet_tests(signal)
# The FFT butterflies (Eigen's kissfft, instantiated in band_pass.cpp) vectorised: the same
# values, as -O3 neither reassociates nor fuses multiply-adds on the base x86-64 target.
set_source_files_properties(src/band_pass.cpp PROPERTIES COMPILE_OPTIONS -O3)
