# Installing formica, and the CMake package plug-ins outside the tree build against.
#
#   cmake --install build --prefix P   installs bin/formica, lib/libformica_core.so, the
#   headers a plug-in includes (include/formica/core/*.h) and lib/cmake/formica/.
#
# An outside project then writes
#   find_package(formica CONFIG REQUIRED)      # CMAKE_PREFIX_PATH=P, or =<this build tree>
#   formica_add_plugin(my_controller my_controller.cc)
# The build tree holds a package of its own (export(...)), so -Dformica_DIR=<build>
# or CMAKE_PREFIX_PATH=<build> works without installing.
include(CMakePackageConfigHelpers)

set(FORMICA_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/formica)

# The installed formica finds the installed core library next to it.
file(RELATIVE_PATH _formica_bin_to_lib ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}
     ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR})
set_target_properties(formica PROPERTIES INSTALL_RPATH "$ORIGIN/${_formica_bin_to_lib}")

install(TARGETS formica RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# What the installed formica finds beside itself (src/core/data_dir.h): <prefix>/share/formica.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/worlds ${PROJECT_SOURCE_DIR}/models ${PROJECT_SOURCE_DIR}/docs
        DESTINATION ${CMAKE_INSTALL_DATADIR}/formica)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scripts/ DESTINATION ${CMAKE_INSTALL_DATADIR}/formica/scripts
        FILES_MATCHING PATTERN "*.py")
install(TARGETS formica_core EXPORT formicaTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

# The headers a plug-in includes: the plug-in interfaces of src/core (the key schema too,
# for a plug-in that declares its keys with it) and every core
# header they include (none of Bullet, OSMesa or the engines). settings.h joins
# when it exists.
set(FORMICA_PLUGIN_HEADERS config.h engine.h error.h geometry.h params.h plugin.h plugin_api.h
    random.h registry.h trace.h world_spec.h diagnostics.h schema.h)
if(EXISTS ${PROJECT_SOURCE_DIR}/src/core/settings.h)
  list(APPEND FORMICA_PLUGIN_HEADERS settings.h)
endif()
list(TRANSFORM FORMICA_PLUGIN_HEADERS PREPEND ${PROJECT_SOURCE_DIR}/src/core/)
install(FILES ${FORMICA_PLUGIN_HEADERS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/formica/core)

# Exported targets (formica::core), installed and in the build tree. The build tree
# holds the package where an install would (<build>/lib/cmake/formica, found with
# CMAKE_PREFIX_PATH=<build>) and a formicaConfig.cmake at its top that forwards there
# (-Dformica_DIR=<build>).
set(FORMICA_BUILD_PACKAGE_DIR ${PROJECT_BINARY_DIR}/${FORMICA_CMAKE_INSTALL_DIR})
install(EXPORT formicaTargets NAMESPACE formica:: DESTINATION ${FORMICA_CMAKE_INSTALL_DIR})
export(EXPORT formicaTargets NAMESPACE formica:: FILE ${FORMICA_BUILD_PACKAGE_DIR}/formicaTargets.cmake)

# formicaConfig.cmake + version file + formicaPlugin.cmake, the same three files in
# the build tree and the install tree.
string(JOIN " " FORMICA_FP_FLAGS_TEXT ${FORMICA_FP_FLAGS})
configure_package_config_file(cmake/formicaConfig.cmake.in ${FORMICA_BUILD_PACKAGE_DIR}/formicaConfig.cmake
  INSTALL_DESTINATION ${FORMICA_CMAKE_INSTALL_DIR} NO_SET_AND_CHECK_MACRO NO_CHECK_REQUIRED_COMPONENTS_MACRO)
configure_file(cmake/formicaPlugin.cmake.in ${FORMICA_BUILD_PACKAGE_DIR}/formicaPlugin.cmake @ONLY)
foreach(dir ${FORMICA_BUILD_PACKAGE_DIR} ${PROJECT_BINARY_DIR})
  write_basic_package_version_file(${dir}/formicaConfigVersion.cmake
    VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
endforeach()
file(WRITE ${PROJECT_BINARY_DIR}/formicaConfig.cmake
     "# The build tree's formica package (-Dformica_DIR=<build>).\n"
     "include(\"${FORMICA_BUILD_PACKAGE_DIR}/formicaConfig.cmake\")\n")
install(FILES ${FORMICA_BUILD_PACKAGE_DIR}/formicaConfig.cmake ${FORMICA_BUILD_PACKAGE_DIR}/formicaConfigVersion.cmake
              ${FORMICA_BUILD_PACKAGE_DIR}/formicaPlugin.cmake
        DESTINATION ${FORMICA_CMAKE_INSTALL_DIR})
