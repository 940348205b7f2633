# formica_builtins: registers every built-in plug-in; formica_app: the subcommands.

# The replay viewer's page (viewer/viewer.html), compiled in as one string; three.js
# is read at run time from Debian's libjs-three.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.html)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.html FORMICA_VIEWER_HTML)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/viewer_page.cc.new
  "// Generated from src/app/viewer/viewer.html by src/app/CMakeLists.txt.\n#include \"app/viewer_page.h\"\n"
  "namespace formica::app {\nconst std::string& ViewerPage() {\n  static const std::string page = R\"FORMICA_VIEWER(${FORMICA_VIEWER_HTML})FORMICA_VIEWER\";\n"
  "  return page;\n}\n}  // namespace formica::app\n")
configure_file(${CMAKE_CURRENT_BINARY_DIR}/viewer_page.cc.new ${CMAKE_CURRENT_BINARY_DIR}/viewer_page.cc COPYONLY)
set(FORMICA_THREE_JS /usr/share/javascript/three/three.min.js CACHE FILEPATH "three.js for formica view (Debian: libjs-three)")
add_library(formica_builtins builtins.cc)
target_link_libraries(formica_builtins PUBLIC formica_core formica_grid formica_physics formica_cpfa
                      formica_foraging formica_random_walk)

add_library(formica_app batch_progress.cc emergent.cc output.cc cmd_calibrate.cc cmd_compare.cc cmd_evaluate.cc cmd_evolve.cc cmd_experiment.cc cmd_plugins.cc cmd_render.cc cmd_validate.cc manifest.cc parallel_options.cc trace_reader.cc trace_writer.cc cmd_view.cc support.cc
            ${CMAKE_CURRENT_BINARY_DIR}/viewer_page.cc)
target_link_libraries(formica_app PUBLIC formica_builtins formica_ga formica_mpi formica_experiments CLI11::CLI11 nlohmann_json::nlohmann_json ZLIB::ZLIB)
target_sources(formica_app PRIVATE ${FORMICA_VERSION_CC})
add_dependencies(formica_app formica_version)
target_compile_definitions(formica_app PRIVATE FORMICA_THREE_JS="${FORMICA_THREE_JS}")

add_executable(formica main.cc)
target_link_libraries(formica PRIVATE formica_app)
set_target_properties(formica PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
