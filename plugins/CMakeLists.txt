# Plug-ins: each folder is one library with a register.cc; they see only src/core.
add_library(formica_cpfa cpfa/cpfa_controller.cc cpfa/register.cc)
target_include_directories(formica_cpfa PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(formica_cpfa PUBLIC formica_core)

add_library(formica_foraging foraging/layouts.cc foraging/register.cc)
target_include_directories(formica_foraging PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(formica_foraging PUBLIC formica_core)

add_library(formica_random_walk random_walk/random_walk.cc random_walk/register.cc)
target_include_directories(formica_random_walk PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(formica_random_walk PUBLIC formica_core)
