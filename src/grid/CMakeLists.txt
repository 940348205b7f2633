# formica_grid: the grid engine of docs/model.md §2–3.
add_library(formica_grid grid_engine.cc grid_timing.cc grid_trace.cc kenneth.cc register.cc)
target_link_libraries(formica_grid PUBLIC formica_core)
