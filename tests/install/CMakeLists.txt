# Issue 19's out-of-tree check for examples/ddsa: scripts/test_install_plugin.sh
# installs this build into a temporary prefix, configures and builds examples/ddsa
# in a clean folder against the installed package (and against the build tree),
# and runs ddsa_check.sh with each: the DDSA evaluated in the grid and the physics
# world and evolved, through --plugin and a world file's plugins:, 1 and 2 threads
# compared.
add_test(NAME install_ddsa_test
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/test_install_plugin.sh ${PROJECT_BINARY_DIR}
          ${PROJECT_SOURCE_DIR}/examples/ddsa formica_ddsa ${CMAKE_CURRENT_SOURCE_DIR}/ddsa_check.sh)
set_tests_properties(install_ddsa_test PROPERTIES LABELS integration TIMEOUT 600)

# Issue 35's stand-alone install: the README's tour by name from another folder with the
# installed formica, the source tree hidden where the machine allows (standalone_check.sh).
add_test(NAME install_standalone_test
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/standalone_check.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install_standalone_test PROPERTIES LABELS "integration;render" TIMEOUT 600)
