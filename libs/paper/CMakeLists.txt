# The paper's numbers (config/paper/keenahan2019.yaml) as value types: the one reader that
# tests, benchmarks and studies use.
roadfleet_library(paper DEPS roadfleet::vehicle roadfleet::road roadfleet::yaml_file yaml-cpp)
roadfleet_tests(paper)
