# A plug-in project outside formica's tree, as a user writes it: it sees only the
# installed package (or a build tree's), never formica's sources.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<formica install prefix>
cmake_minimum_required(VERSION 3.22)
project(formica_test_outside LANGUAGES CXX)

find_package(formica CONFIG REQUIRED)
# The good test plug-in (controller test.straight): its one source includes only "core/plugin_api.h".
formica_add_plugin(formica_test_outside ../test_plugin.cc)
target_compile_definitions(formica_test_outside PRIVATE FORMICA_TEST_PLUGIN_GOOD=1)
