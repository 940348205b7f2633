# formica_core: ids, geometry and units, random streams, YAML config with
# file:line errors, plug-in interfaces and registry, the Evaluation contract.
add_library(formica_core
  config.cc diagnostics.cc engine.cc error.cc io.cc parallel.cc params.cc random.cc registry.cc settings.cc stats.cc
  world_spec.cc)
target_include_directories(formica_core PUBLIC ${PROJECT_SOURCE_DIR}/src ${PCG_INCLUDE_DIR})
target_link_libraries(formica_core
  PUBLIC yaml-cpp Eigen3::Eigen Threads::Threads
  PRIVATE Boost::headers)
