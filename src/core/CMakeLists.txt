# formica_core: ids, geometry and units, random streams, YAML config with
# file:line errors, plug-in interfaces and registry, the Evaluation contract,
# plug-in loading. A shared library (lib/libformica_core.so), so that the
# `formica` executable, the tests and plug-ins loaded at run time share one
# copy of it: one Registry type, one ConfigError, one set of typeinfo.
# -fno-semantic-interposition lets calls inside the library stay direct (and
# inlinable), as they were when it was static.
add_library(formica_core SHARED
  config.cc data_dir.cc diagnostics.cc engine.cc error.cc error_profile.cc io.cc parallel.cc params.cc plugin_loader.cc process.cc random.cc trace.cc
  registry.cc schema.cc settings.cc stats.cc world_spec.cc)
add_library(formica::core ALIAS formica_core)
set_target_properties(formica_core PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  EXPORT_NAME core
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
target_compile_options(formica_core PRIVATE -fno-semantic-interposition)
target_include_directories(formica_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/formica>)
target_link_libraries(formica_core
  PUBLIC yaml-cpp Eigen3::Eigen Threads::Threads
  PRIVATE Boost::headers ${CMAKE_DL_LIBS})
