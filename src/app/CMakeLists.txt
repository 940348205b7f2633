# formica_builtins: registers every built-in plug-in; formica_app: the subcommands.
add_library(formica_builtins builtins.cc)
target_link_libraries(formica_builtins PUBLIC formica_core formica_grid formica_physics formica_cpfa
                      formica_foraging formica_random_walk)

add_library(formica_app batch_progress.cc emergent.cc output.cc cmd_calibrate.cc cmd_compare.cc cmd_evaluate.cc cmd_evolve.cc cmd_experiment.cc cmd_plugins.cc cmd_render.cc cmd_validate.cc manifest.cc parallel_options.cc trace_writer.cc)
target_link_libraries(formica_app PUBLIC formica_builtins formica_ga formica_mpi formica_experiments CLI11::CLI11 nlohmann_json::nlohmann_json ZLIB::ZLIB)
target_sources(formica_app PRIVATE ${FORMICA_VERSION_CC})
add_dependencies(formica_app formica_version)
target_compile_definitions(formica_app PRIVATE FORMICA_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")

add_executable(formica main.cc)
target_link_libraries(formica PRIVATE formica_app)
set_target_properties(formica PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
