# The DDSA controller as a project of its own, built against an installed formica
# (or a formica build tree): nothing here reaches into formica's sources.
#
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<formica install prefix or build tree>
#   cmake --build build              # build/libformica_ddsa.so (+ build/ddsa_test with GTest)
#   ctest --test-dir build           # the spiral's unit tests
cmake_minimum_required(VERSION 3.22)
project(formica_ddsa CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
option(DDSA_WERROR "Treat warnings as errors" OFF)

find_package(formica CONFIG REQUIRED)

# The plug-in: libformica_ddsa.so, loaded with `formica --plugin build/libformica_ddsa.so`
# or a world file's `plugins:` key (ddsa-grid.yaml, ddsa-physics.yaml).
formica_add_plugin(formica_ddsa ddsa.cc)

set(DDSA_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
if(DDSA_WERROR)
  list(APPEND DDSA_WARNINGS -Werror)
endif()
target_compile_options(formica_ddsa PRIVATE ${DDSA_WARNINGS})

# The spiral's unit tests, where GoogleTest is installed.
find_package(GTest QUIET)
if(GTest_FOUND)
  enable_testing()
  add_executable(ddsa_test ddsa_test.cc ddsa.cc)
  target_link_libraries(ddsa_test PRIVATE formica::core GTest::gtest_main)
  target_compile_features(ddsa_test PRIVATE cxx_std_20)
  target_compile_options(ddsa_test PRIVATE ${FORMICA_FP_FLAGS} ${DDSA_WARNINGS})
  add_test(NAME ddsa_test COMMAND ddsa_test)
else()
  message(STATUS "formica_ddsa: GTest not found, ddsa_test not built")
endif()
