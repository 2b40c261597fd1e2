# discovery-server: the depot's Fast DDS Discovery Server (cellular profile), a thin main on
# services/common (service YAML, health, exit codes); the server is its participant profile.
add_executable(discovery-server src/main.cpp)
target_link_libraries(discovery-server PRIVATE roadfleet::service_common CLI11::CLI11 fastrtps)
target_compile_options(discovery-server PRIVATE -Wall -Wextra)
