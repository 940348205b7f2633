# formica_add_test(NAME SOURCES a.cc b.cc LIBS lib... LABELS unit|integration|render|slow [CLI])
#
# One GoogleTest executable per call; every test it contains is registered with
# ctest under the given labels, so `ctest -L unit` runs the fast set. Sources include
# from the project root ("tests/test_worlds.h", "core/..." through the libraries).
# CLI: the test runs the `formica` binary, named to it as FORMICA_BIN and built first.
function(formica_add_test name)
  cmake_parse_arguments(ARG "CLI" "" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT ARG_LABELS)
    message(FATAL_ERROR "formica_add_test(${name}): LABELS is required")
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    FORMICA_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    FORMICA_BINARY_DIR="${CMAKE_BINARY_DIR}")
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR})
  if(ARG_CLI)
    target_compile_definitions(${name} PRIVATE FORMICA_BIN="$<TARGET_FILE:formica>")
    add_dependencies(${name} formica)
  endif()
  # Labels are set after discovery: gtest_discover_tests flattens a list given as
  # PROPERTIES LABELS "a;b", so a second label would be lost.
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
    TEST_LIST ${name}_TESTS
    DISCOVERY_TIMEOUT 30)
  set(labels_file ${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake)
  file(WRITE ${labels_file}
    "if(${name}_TESTS)\n  set_tests_properties(\${${name}_TESTS} PROPERTIES LABELS \"${ARG_LABELS}\")\nendif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${labels_file})
endfunction()
