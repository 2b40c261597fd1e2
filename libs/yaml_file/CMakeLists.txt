# Reading YAML configuration files with errors that name the file, line and key: the one
# loader every configuration reader (vehicles, paper, scenario, pipeline, services) uses.
roadfleet_library(yaml_file DEPS yaml-cpp)
roadfleet_tests(yaml_file)
