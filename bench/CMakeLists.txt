# Benchmarks print figures; they never gate a test.
add_executable(grid_bench grid_bench.cc)
target_link_libraries(grid_bench PRIVATE formica_builtins benchmark::benchmark)
target_compile_definitions(grid_bench PRIVATE FORMICA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
set_target_properties(grid_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

add_executable(evolve_bench evolve_bench.cc)
target_link_libraries(evolve_bench PRIVATE formica_builtins formica_ga)
target_compile_definitions(evolve_bench PRIVATE FORMICA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
set_target_properties(evolve_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

add_executable(physics_bench physics_bench.cc)
target_link_libraries(physics_bench PRIVATE formica_builtins)
target_compile_definitions(physics_bench PRIVATE FORMICA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
set_target_properties(physics_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

add_executable(render_bench render_bench.cc)
target_link_libraries(render_bench PRIVATE formica_builtins)
target_compile_definitions(render_bench PRIVATE FORMICA_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                           FORMICA_BINARY_DIR="${CMAKE_BINARY_DIR}")
set_target_properties(render_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

add_executable(camera_bench camera_bench.cc)
target_link_libraries(camera_bench PRIVATE formica_builtins)
target_compile_definitions(camera_bench PRIVATE FORMICA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
set_target_properties(camera_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

add_executable(grid_distributions grid_distributions.cc)
target_link_libraries(grid_distributions PRIVATE formica_builtins)
target_compile_definitions(grid_distributions PRIVATE FORMICA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
set_target_properties(grid_distributions PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
