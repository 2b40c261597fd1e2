roadfleet_library(pipeline DEPS roadfleet::export roadfleet::consensus roadfleet::roughness roadfleet::geo roadfleet::passfile
                  roadfleet::inverse roadfleet::road yaml-cpp nlohmann_json::nlohmann_json spdlog::spdlog)
roadfleet_tests(pipeline DEPS roadfleet::scenario roadfleet::campaign)
