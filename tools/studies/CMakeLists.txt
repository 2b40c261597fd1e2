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

# campaign_matrix: accuracy on the randomised campaigns of config/studies/campaign_matrix.yaml.
find_package(Threads REQUIRED)
add_executable(campaign_matrix campaign_matrix.cpp)
target_link_libraries(campaign_matrix PRIVATE roadfleet::campaign roadfleet::pipeline CLI11::CLI11 spdlog::spdlog
                      Threads::Threads)
target_compile_options(campaign_matrix PRIVATE -Wall -Wextra)
# Three tuning campaigns (S2: sprung masses; S4: mixed, SNR 300, junction; S6: mixed,
# SNR 1000, IRI -9 % in every section before D27) with the default method, and limits it
# meets (measured: 39 sections, median 3.5 %, bias -3.6 %; before D31 1.2 %, +0.3 %: there
# S6's search stopped on a truck with no rear unsprung mass at a higher J, 0.055 against
# 0.050, whose roughness happened to be closer; without D27's vehicle shift the bias is
# worse again).
add_test(NAME campaign_matrix_tuning_accuracy
         COMMAND campaign_matrix --config config/studies/campaign_matrix.yaml --seeds 2 4 6 --threads 2
                 --out ${CMAKE_CURRENT_BINARY_DIR}/campaign_matrix_tuning_accuracy --check
                 --max-median-error 0.04 --max-abs-bias 0.04
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(campaign_matrix_tuning_accuracy PROPERTIES LABELS accuracy TIMEOUT 900)
# The mixed fleet whose consensus amplified every profile alike (seed 167, 9 vehicles,
# SNR 30; docs/decisions.md D30, D31): median IRI error +287 % without the plausibility
# penalty, +6.7 % with it.
add_test(NAME campaign_matrix_amplifying_fleet
         COMMAND campaign_matrix --config config/studies/campaign_matrix.yaml --seeds 167 --threads 2
                 --out ${CMAKE_CURRENT_BINARY_DIR}/campaign_matrix_amplifying_fleet --check
                 --max-median-error 0.15 --max-abs-bias 0.15
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(campaign_matrix_amplifying_fleet PROPERTIES LABELS accuracy TIMEOUT 600)
