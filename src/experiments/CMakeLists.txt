# formica_experiments: the study's experiments (sweeps, replicates, swapping, reports).
add_library(formica_experiments experiment.cc runner.cc compare.cc calibration.cc)
target_link_libraries(formica_experiments PUBLIC formica_core formica_ga PRIVATE nlohmann_json::nlohmann_json)
