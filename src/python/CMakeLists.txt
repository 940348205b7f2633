# The Python module `formica` (docs/python.md): a package folder holding the compiled
# extension formica/_formica*.so (pybind11, from Debian's pybind11-dev) and the pure-Python
# part (formica/__init__.py). It is built for Debian's own python3 (/usr/bin/python3), whose
# numpy and pytest come from Debian, whatever python3 is first on PATH.
#
#   build tree: build/python/formica      (PYTHONPATH=build/python)
#   installed:  <prefix>/lib/python3.X/dist-packages/formica (on Debian's python3 path for
#               the prefix /usr/local; FORMICA_PYTHON_INSTALL_DIR to put it elsewhere)
find_program(FORMICA_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT FORMICA_SYSTEM_PYTHON)
  set(FORMICA_SYSTEM_PYTHON python3)
endif()
set(Python_EXECUTABLE ${FORMICA_SYSTEM_PYTHON})
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

set(FORMICA_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/formica)
# NO_EXTRAS: no link-time optimisation (the floating-point flags stay those of each object)
# and no stripping.
pybind11_add_module(formica_python MODULE NO_EXTRAS module.cc bind_run.cc bind_registry.cc py_controller.cc)
target_link_libraries(formica_python PRIVATE formica_app)
target_include_directories(formica_python PRIVATE ${PROJECT_SOURCE_DIR}/src)
# Bound types (Rng, Observation...) keep pybind11's default hidden visibility; the
# floating-point flags are the project's (add_compile_options above).
set_target_properties(formica_python PROPERTIES
  OUTPUT_NAME _formica
  LIBRARY_OUTPUT_DIRECTORY ${FORMICA_PYTHON_DIR}
  BUILD_RPATH "$ORIGIN/../../lib")

# The pure-Python part, linked into the build tree's package (edits show at once).
file(MAKE_DIRECTORY ${FORMICA_PYTHON_DIR})
foreach(_py __init__.py)
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/formica/${_py} ${FORMICA_PYTHON_DIR}/${_py} SYMBOLIC)
endforeach()

set(FORMICA_PYTHON_INSTALL_DIR lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages
    CACHE STRING "where cmake --install puts the Python package formica (relative to the prefix)")
file(RELATIVE_PATH _formica_py_to_lib ${CMAKE_INSTALL_PREFIX}/${FORMICA_PYTHON_INSTALL_DIR}/formica
     ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR})
set_target_properties(formica_python PROPERTIES INSTALL_RPATH "$ORIGIN/${_formica_py_to_lib}")
install(TARGETS formica_python LIBRARY DESTINATION ${FORMICA_PYTHON_INSTALL_DIR}/formica)
install(FILES formica/__init__.py DESTINATION ${FORMICA_PYTHON_INSTALL_DIR}/formica)
