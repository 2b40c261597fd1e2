# paper_studies: the paper's studies (Table 3, Figure 7, Table 5, noise and fleet size)
# on synthetic data, writing CSV and PNG plots (gnuplot, if installed).
add_executable(paper_studies paper_studies.cpp)
target_link_libraries(paper_studies PRIVATE roadfleet::consensus roadfleet::simulation roadfleet::road roadfleet::roughness
                      roadfleet::paper CLI11::CLI11)
target_include_directories(paper_studies PRIVATE ${PROJECT_SOURCE_DIR}/libs/consensus/testsupport)
target_compile_definitions(paper_studies PRIVATE ROADFLEET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(paper_studies PRIVATE -Wall -Wextra)

# campaign_study: one simulated campaign through the offline pipeline, judged per section
# (sweeps of scenario and pipeline settings; the acceptance tests assert the defaults).
add_executable(campaign_study campaign_study.cpp)
target_link_libraries(campaign_study PRIVATE roadfleet::pipeline roadfleet::scenario CLI11::CLI11)
target_compile_options(campaign_study PRIVATE -Wall -Wextra)
