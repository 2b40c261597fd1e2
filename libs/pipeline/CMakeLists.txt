roadfleet_library(pipeline DEPS roadfleet::yaml_file roadfleet::export roadfleet::consensus roadfleet::roughness roadfleet::signal roadfleet::geo roadfleet::passfile
                  roadfleet::inverse roadfleet::road yaml-cpp nlohmann_json::nlohmann_json spdlog::spdlog)
roadfleet_tests(pipeline DEPS roadfleet::scenario roadfleet::campaign)
# fast_path_bench: fast-path sections/s on the demo campaign with known vehicles (issue 10).
roadfleet_benchmark(pipeline DEPS roadfleet::scenario)
if(ROADFLEET_BUILD_BENCHMARKS)
  target_compile_definitions(pipeline_bench PRIVATE ROADFLEET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
